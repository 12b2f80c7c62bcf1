// The element types that file formats store, and how readers keep them: uint8, uint16,
// int16 and float32 voxels as they are, every other real type (int8, int32, uint32,
// int64, uint64, float64) converted to float32, as the NIfTI reader does.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>

#include "volvis/io/rescale.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {

enum class StoredType {
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Float32,
    Float64
};

std::size_t stored_size(StoredType type);
std::string_view to_string(StoredType type);  // "int8", ..., "float64"
// The voxel type values of `type` are kept in: their own, or float32.
VoxelType kept_voxel_type(StoredType type);
// True for the four types kept as they are, byte for byte.
bool kept_as_is(StoredType type);

// Calls f(T{}) with T the C++ type of `type`.
template <typename F>
decltype(auto) visit_stored_type(StoredType type, F&& f) {
    switch (type) {
        case StoredType::Int8:
            return f(std::int8_t{});
        case StoredType::UInt8:
            return f(std::uint8_t{});
        case StoredType::Int16:
            return f(std::int16_t{});
        case StoredType::UInt16:
            return f(std::uint16_t{});
        case StoredType::Int32:
            return f(std::int32_t{});
        case StoredType::UInt32:
            return f(std::uint32_t{});
        case StoredType::Int64:
            return f(std::int64_t{});
        case StoredType::UInt64:
            return f(std::uint64_t{});
        case StoredType::Float32:
            return f(float{});
        case StoredType::Float64:
            break;
    }
    return f(double{});
}

// Allocates the volume that holds dx*dy*dz values of `type` (kept_voxel_type(type)),
// checking the dimensions and the budget as allocate_volume() does.
Volume allocate_stored_volume(const std::string& path, std::int64_t dx, std::int64_t dy,
                              std::int64_t dz, StoredType type,
                              const ReadOptions& options);

// Swaps `values` (whole values of `type` in `order`) to the machine's order in place and
// writes them, converted to the volume's type, to the voxels from index `first` on. The
// caller updates the range once every voxel is filled.
void store_values(std::span<std::byte> values, StoredType type, ByteOrder order,
                  Volume& volume, std::size_t first);

// Fills every voxel of `volume` (from allocate_stored_volume) with values of `type` in
// `order` read from `in`, and sets the range: straight into the volume for the kept
// types, a chunk at a time converted for the others. Throws Error "truncated ..." naming
// `path` if the stream ends early.
void read_stored_values(std::istream& in, const std::string& path, StoredType type,
                        ByteOrder order, Volume& volume);

// The same for values written as text, separated by white space (the ASCII encodings of
// the VTK formats), each value v taken as rescale(v), rounded to the nearest integer for
// integer types (legacy VTK's ASCII colour scalars are bytes over 255): throws Error
// naming `path` if a value is not a number, lies outside the range of `type`, or the
// text ends early. Text after the last value is not read.
void read_text_values(std::istream& in, const std::string& path, StoredType type,
                      Volume& volume, Rescale rescale = {});

}  // namespace volvis::io
