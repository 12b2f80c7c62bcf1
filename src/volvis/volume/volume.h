// Volume: a regular grid of scalar voxels, stored x fastest (index x + dx*(y + dy*z)) in
// the voxel type the file had, with its physical spacing, its orientation where the file
// gives one, and cached value range. The
// voxels are the volume's own, or storage held by someone else (an array of another
// library, a memory-mapped file) that the volume keeps alive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/util/large_arrays.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/orientation.h"

namespace volvis {

enum class VoxelType { UInt8, UInt16, Int16, Float32 };

std::size_t voxel_size(VoxelType type);
std::string_view to_string(VoxelType type);  // "uint8", "uint16", "int16", "float32"
// Parses the names above plus common aliases (uchar, ushort, short, float); throws Error.
VoxelType parse_voxel_type(std::string_view name);

template <typename T>
struct VoxelTypeOf;
template <>
struct VoxelTypeOf<std::uint8_t> {
    static constexpr VoxelType value = VoxelType::UInt8;
};
template <>
struct VoxelTypeOf<std::uint16_t> {
    static constexpr VoxelType value = VoxelType::UInt16;
};
template <>
struct VoxelTypeOf<std::int16_t> {
    static constexpr VoxelType value = VoxelType::Int16;
};
template <>
struct VoxelTypeOf<float> {
    static constexpr VoxelType value = VoxelType::Float32;
};

// Calls f(T{}) with T the C++ type of `type`, so generic code is written once per type.
template <typename F>
decltype(auto) visit_voxel_type(VoxelType type, F&& f) {
    switch (type) {
        case VoxelType::UInt8:
            return f(std::uint8_t{});
        case VoxelType::UInt16:
            return f(std::uint16_t{});
        case VoxelType::Int16:
            return f(std::int16_t{});
        case VoxelType::Float32:
            break;
    }
    return f(float{});
}

struct ValueRange {
    float min = 0.f, max = 0.f;
};

// The minimum and maximum finite voxel value of voxels given in parts, so that a reader
// computes the range of each part while it is still in cache from being read.
class ValueRangeAccumulator {
  public:
    // Adds whole voxels of `type` in the machine's byte order.
    void add(std::span<const std::byte> voxels, VoxelType type);
    // Zero if no finite value was added.
    ValueRange range() const;

  private:
    float lo_ = std::numeric_limits<float>::infinity(), hi_ = -lo_;
};

class Volume {
  public:
    Volume() = default;
    // Allocates zeroed voxels. Throws Error if a dimension is not positive or the voxel
    // count overflows.
    Volume(Vec3i dims, VoxelType type, Vec3f spacing = {1.f, 1.f, 1.f});
    // Wraps voxels stored elsewhere, without copying them: `voxels` holds exactly the
    // volume's bytes in its layout and stays valid while `owner` lives, which the volume
    // (and every volume moved from it) shares. Whoever writes through the non-const
    // accessors writes that storage; the library writes no voxels of a const Volume.
    // range() is zero until update_range(). Throws Error as above, or if the size of
    // `voxels` is not dims times the voxel size.
    Volume(Vec3i dims, VoxelType type, Vec3f spacing, std::span<std::byte> voxels,
           std::shared_ptr<const void> owner);

    // Copies hold their voxels themselves, also when `other` wraps external storage.
    Volume(const Volume& other);
    Volume(Volume&& other) noexcept;
    Volume& operator=(const Volume& other);
    Volume& operator=(Volume&& other) noexcept;
    ~Volume() = default;

    Vec3i dims() const { return dims_; }
    Vec3f spacing() const { return spacing_; }
    void set_spacing(
        Vec3f spacing);  // throws Error unless every component is finite and > 0
    VoxelType type() const { return type_; }
    // Where the voxels lie in the file's space; nullopt for files that do not say (raw
    // data, .fld, TIFF, built-in volumes).
    const std::optional<Orientation>& orientation() const { return orientation_; }
    void set_orientation(std::optional<Orientation> orientation) {
        orientation_ = orientation;
    }
    // Whether the orientation places the volume in a patient's anatomy.
    bool has_patient_coordinates() const {
        return orientation_.has_value() && orientation_->patient;
    }
    std::size_t voxel_count() const { return std::size_t(dims_.x) * dims_.y * dims_.z; }
    std::size_t byte_size() const { return bytes_.size(); }
    bool empty() const { return bytes_.empty(); }
    // Whether the voxels are storage of another owner (the constructor above).
    bool external() const { return owner_ != nullptr; }

    std::size_t index(int x, int y, int z) const {
        return std::size_t(x) +
               std::size_t(dims_.x) * (std::size_t(y) + std::size_t(dims_.y) * z);
    }

    // Typed access; T must match type() (checked in debug builds).
    template <typename T>
    const T* data() const {
        return reinterpret_cast<const T*>(bytes_.data());
    }
    template <typename T>
    T* data() {
        return reinterpret_cast<T*>(bytes_.data());
    }
    std::span<const std::byte> bytes() const { return bytes_; }
    std::span<std::byte> bytes() { return bytes_; }

    // One voxel as float, for code off the hot path (tests, statistics, writers).
    float value(int x, int y, int z) const;

    // The minimum and maximum finite voxel value (NaN and infinities ignored). Computed by
    // update_range(), which whoever fills the voxels must call once they are final.
    ValueRange range() const { return range_; }
    void update_range();
    // Sets the range that a reader accumulated while it filled every voxel.
    void set_range(const ValueRangeAccumulator& range) { range_ = range.range(); }

  private:
    Vec3i dims_{0, 0, 0};
    Vec3f spacing_{1.f, 1.f, 1.f};
    VoxelType type_ = VoxelType::UInt8;
    std::optional<Orientation> orientation_;
    LargeArray<std::byte> owned_;        // empty when the voxels are external
    std::shared_ptr<const void> owner_;  // keeps external voxels alive
    std::span<std::byte> bytes_;         // owned_, or the external voxels
    ValueRange range_;
};

// Voxel count times voxel size, or throws Error naming `subject` if any dimension is not
// positive or the product overflows 64 bits.
std::uint64_t checked_volume_bytes(std::string_view subject, std::int64_t dx,
                                   std::int64_t dy, std::int64_t dz, VoxelType type);

}  // namespace volvis
