// Building blocks that every reader and writer shares: file sizes, the memory budget, and
// moving voxel bytes between streams and volumes in either byte order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <system_error>
#include <vector>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// Appends `path` to `files` unless that is null: each reader names every file it reads.
inline void note_read(FileList* files, const std::string& path) {
    if (files) files->push_back(path);
}

// True if a writer is to write the format of `extension` (lower case, with the dot, such
// as ".nhdr"): options.format when it is set, else the end of `path`.
bool writes_format(const std::string& path, const WriteOptions& options,
                   std::string_view extension);

// The regular files directly in `folder` (links followed), in no particular order. The
// first sets `ec` if the folder cannot be listed, also part way; the second throws Error
// "FOLDER: cannot list the folder: ...".
std::vector<std::filesystem::path> regular_files_in(const std::string& folder,
                                                    std::error_code& ec);
std::vector<std::filesystem::path> regular_files_in(const std::string& folder);

// Size of the file in bytes; throws Error naming the file if it cannot be opened.
std::uint64_t file_size(const std::string& path);

// Throws Error unless `bytes` fits within options.max_memory.
void check_memory_budget(const std::string& path, std::uint64_t bytes,
                         const ReadOptions& options);

// Allocates a volume after checking the dimensions (positive, no overflow) and the
// budget.
Volume allocate_volume(const std::string& path, std::int64_t dx, std::int64_t dy,
                       std::int64_t dz, VoxelType type, const ReadOptions& options);

// Where `bytes` of voxel data start within the `available` bytes that follow a header:
// after `skip` bytes, or with a skip of -1 right at the end (NRRD's byte skip, MetaImage's
// HeaderSize). Throws Error naming `data_path` unless exactly `bytes` remain there.
std::uint64_t locate_voxel_data(const std::string& data_path, std::uint64_t available,
                                std::int64_t skip, std::uint64_t bytes);

// Reads exactly `volume.byte_size()` bytes into the volume's own storage, without a copy,
// in chunks that are each converted from `order` in place and added to the volume's range
// while still in cache, reporting each to a Progress; throws Error "truncated ..." if the
// stream ends early.
void read_voxels(std::istream& in, const std::string& path, Volume& volume,
                 ByteOrder order);

// The bytes read_voxels() and write_voxels() move at a time: large enough that each
// costs one system call, small enough to stay in cache for the byte swap and the range.
constexpr std::size_t kVoxelChunkBytes = std::size_t(4) << 20;

// Swaps the bytes of every value of `value_size` bytes (1, 2, 4 or 8) if `order` is not
// the machine's.
void to_native_order(std::span<std::byte> values, std::size_t value_size,
                     ByteOrder order);
// The same for voxels of `type`.
void to_native_order(std::span<std::byte> voxels, VoxelType type, ByteOrder order);

// Converts voxels filled in `order` (inflated, say) to the machine's order and updates the
// range, in one pass over the volume, a chunk at a time.
void finish_voxels(Volume& volume, ByteOrder order);

// Writes the voxels in `order`.
void write_voxels(std::ostream& out, const Volume& volume, ByteOrder order);

}  // namespace volvis::io
