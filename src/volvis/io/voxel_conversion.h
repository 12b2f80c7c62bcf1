// The one rule by which every reader turns the element type a file stores into one of the
// four voxel types a Volume has (docs/formats.md, "Voxel types"):
//
//   uint8, uint16, int16, float32   kept as they are;
//   int8                            int16, exactly;
//   int32, uint32, int64, uint64,   float32: exact for integers of magnitude up to 2^24
//   float64                         and for doubles that are floats; other values are
//                                   rounded to the nearest float, and the reader notes
//                                   on standard error how many were.
//
// Values that a file rescales (DICOM, NIfTI) take the type of rescaled_type() instead.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>

#include "volvis/io/rescale.h"
#include "volvis/io/volume_io.h"
#include "volvis/volume/volume.h"

namespace volvis::io {

// StoredType, the element types of files, is declared in volume_io.h.
std::size_t stored_size(StoredType type);
std::string_view to_string(StoredType type);  // "int8", ..., "float64"
// The names above, those of parse_voxel_type(), and the C names (char, int, uint,
// double, ...) that raw layouts use; throws Error.
StoredType parse_stored_type(std::string_view name);
// The stored type of the same name as a voxel type.
StoredType stored_type_of(VoxelType type);
// The voxel type that the rule above reads `type` as.
VoxelType converted_type(StoredType type);

template <typename T>
struct StoredTypeOf;
#define VOLVIS_STORED_TYPE(CType, Name)                       \
    template <>                                               \
    struct StoredTypeOf<CType> {                              \
        static constexpr StoredType value = StoredType::Name; \
    }
VOLVIS_STORED_TYPE(std::int8_t, Int8);
VOLVIS_STORED_TYPE(std::uint8_t, UInt8);
VOLVIS_STORED_TYPE(std::int16_t, Int16);
VOLVIS_STORED_TYPE(std::uint16_t, UInt16);
VOLVIS_STORED_TYPE(std::int32_t, Int32);
VOLVIS_STORED_TYPE(std::uint32_t, UInt32);
VOLVIS_STORED_TYPE(std::int64_t, Int64);
VOLVIS_STORED_TYPE(std::uint64_t, UInt64);
VOLVIS_STORED_TYPE(float, Float32);
VOLVIS_STORED_TYPE(double, Float64);
#undef VOLVIS_STORED_TYPE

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

// Converts stored values into the voxels of a volume of converted_type(stored) by the
// rule above, part by part, keeping the volume's range and a count of the values that
// changed.
class VoxelConverter {
  public:
    VoxelConverter(Volume& volume, StoredType stored);

    // Converts `values` (whole values of the stored type, in the machine's byte order)
    // into voxels first, first + 1, ... of the volume.
    void convert(std::span<const std::byte> values, std::size_t first);

    // Sets the volume's range, and prints "note: PATH: N of M TYPE values are not exact
    // in float32; rounded" to standard error if any changed.
    void finish(const std::string& path);

  private:
    Volume& volume_;
    StoredType stored_;
    ValueRangeAccumulator range_;
    std::uint64_t converted_ = 0, changed_ = 0;
};

// The bytes of dx * dy * dz values of `type`; throws Error naming `subject` as
// checked_volume_bytes() does.
std::uint64_t stored_volume_bytes(std::string_view subject, std::int64_t dx,
                                  std::int64_t dy, std::int64_t dz, StoredType type);

// Reads the volume's voxel count of `stored` values in `order` into a volume of
// converted_type(stored): straight in with read_voxels() where the types are the same,
// else a chunk at a time through a VoxelConverter.
void read_stored_voxels(std::istream& in, const std::string& path, Volume& volume,
                        StoredType stored, ByteOrder order);

// The same for stored values already in memory (inflated, say), which it puts in the
// machine's order in place.
void convert_voxels(std::span<std::byte> values, const std::string& path, Volume& volume,
                    StoredType stored, ByteOrder order);

// The same for values written as text, separated by white space (the ASCII encodings of
// the VTK formats), each value v taken as rescale(v), rounded to the nearest integer for
// integer types (legacy VTK's ASCII colour scalars are bytes over 255): throws Error
// naming `path` if a value is not a number, lies outside the range of `stored`, or the
// text ends early. Text after the last value is not read.
void read_text_voxels(std::istream& in, const std::string& path, Volume& volume,
                      StoredType stored, Rescale rescale = {});

}  // namespace volvis::io
