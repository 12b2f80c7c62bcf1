// The replies of the child processes that run the HDF5 library (hdf5.cpp) to the parent:
// the dataset that a first look at the file found, or the message of the Error that the
// child threw. A reply lies in memory shared with the child, kHdf5ReplyBytes of it, as
//
//   payload size   uint32
//   payload        dataset: stored type (uint8), dims x, y, z (int64 each),
//                  spacing x, y, z (float32 each), then the dataset's name;
//                  error: the message's text
//
// in the machine's byte order. The child is driven by a damaged file through a library
// that may write anywhere before it dies, so the parent trusts nothing in a reply: every
// size, value and byte of text is checked, and a reply that fails a check is refused with
// a one-line Error naming the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "volvis/io/volume_io.h"

namespace volvis::io {

constexpr std::size_t kHdf5ReplyBytes = 8192;

// The dataset to read as the volume: its name in the file, its size (the last three
// dimensions of the dataset, x first, perhaps cut to an Imaris file's image size), its
// element type and the volume's spacing.
struct Hdf5Dataset {
    std::string name;
    std::int64_t dims[3] = {0, 0, 0};
    StoredType stored = StoredType::UInt8;
    float spacing[3] = {1.f, 1.f, 1.f};

    bool operator==(const Hdf5Dataset&) const = default;
};

// Throws Error naming `path` unless `dataset` can be read as a volume: a name of under
// 4096 bytes that starts with '/' and holds no NUL, an element type that StoredType
// has, dimensions from 1 to 2^31 - 1 and a finite positive spacing.
void check_hdf5_dataset(const std::string& path, const Hdf5Dataset& dataset);

// Write a reply of each kind into `reply` (kHdf5ReplyBytes at least): `dataset` must have
// passed check_hdf5_dataset(); a message too long for the reply is cut.
void encode_hdf5_dataset(const Hdf5Dataset& dataset, std::span<std::byte> reply);
void encode_hdf5_error(std::string_view message, std::span<std::byte> reply);

// Read a reply of each kind, as the parent does for a child that ended well (the
// dataset) or with an Error (its message), or throw Error naming `path` for a damaged
// one. The dataset has passed check_hdf5_dataset(); the message is one line that starts
// with "PATH: ", as the child's Errors do.
Hdf5Dataset decode_hdf5_dataset(const std::string& path,
                                std::span<const std::byte> reply);
std::string decode_hdf5_error(const std::string& path, std::span<const std::byte> reply);

}  // namespace volvis::io
