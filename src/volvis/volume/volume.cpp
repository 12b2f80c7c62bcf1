#include "volvis/volume/volume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "volvis/util/error.h"

namespace volvis {

std::size_t voxel_size(VoxelType type) {
    return visit_voxel_type(type, [](auto t) { return sizeof(t); });
}

std::string_view to_string(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return "uint8";
        case VoxelType::UInt16:
            return "uint16";
        case VoxelType::Int16:
            return "int16";
        case VoxelType::Float32:
            return "float32";
    }
    return "float32";
}

VoxelType parse_voxel_type(std::string_view name) {
    if (name == "uint8" || name == "uchar" || name == "byte" || name == "u8")
        return VoxelType::UInt8;
    if (name == "uint16" || name == "ushort" || name == "u16") return VoxelType::UInt16;
    if (name == "int16" || name == "short" || name == "i16") return VoxelType::Int16;
    if (name == "float32" || name == "float" || name == "f32") return VoxelType::Float32;
    throw Error(str_cat("unknown voxel type '", name,
                        "' (known: uint8, uint16, int16, float32)"));
}

std::uint64_t checked_volume_bytes(std::string_view subject, std::int64_t dx,
                                   std::int64_t dy, std::int64_t dz, VoxelType type) {
    if (dx <= 0 || dy <= 0 || dz <= 0)
        throw Error(subject, str_cat("dimensions ", dx, "x", dy, "x", dz,
                                     " must all be positive"));
    constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
    std::uint64_t bytes = voxel_size(type);
    for (std::int64_t d : {dx, dy, dz}) {
        if (bytes > kMax / std::uint64_t(d))
            throw Error(subject,
                        str_cat("dimensions ", dx, "x", dy, "x", dz, " overflow"));
        bytes *= std::uint64_t(d);
    }
    return bytes;
}

Volume::Volume(Vec3i dims, VoxelType type, Vec3f spacing) : dims_(dims), type_(type) {
    std::uint64_t bytes = checked_volume_bytes("volume", dims.x, dims.y, dims.z, type);
    if (bytes > std::numeric_limits<std::size_t>::max() / 2)
        throw Error("volume", "too large to allocate");
    set_spacing(spacing);
    owned_.resize(std::size_t(bytes));
    bytes_ = owned_;
}

Volume::Volume(Vec3i dims, VoxelType type, Vec3f spacing, std::span<std::byte> voxels,
               std::shared_ptr<const void> owner)
    : dims_(dims), type_(type), owner_(std::move(owner)), bytes_(voxels) {
    std::uint64_t bytes = checked_volume_bytes("volume", dims.x, dims.y, dims.z, type);
    if (bytes != voxels.size())
        throw Error("volume", str_cat(dims.x, "x", dims.y, "x", dims.z, " ",
                                      to_string(type), " voxels take ", bytes,
                                      " bytes, the storage given holds ", voxels.size()));
    if (!owner_) throw Error("volume", "external voxels need an owner");
    set_spacing(spacing);
}

Volume::Volume(const Volume& other)
    : dims_(other.dims_),
      spacing_(other.spacing_),
      type_(other.type_),
      orientation_(other.orientation_),
      owned_(other.bytes_.begin(), other.bytes_.end()),
      bytes_(owned_),
      range_(other.range_) {}

Volume::Volume(Volume&& other) noexcept
    : dims_(other.dims_),
      spacing_(other.spacing_),
      type_(other.type_),
      orientation_(other.orientation_),
      owned_(std::move(other.owned_)),
      owner_(std::move(other.owner_)),
      bytes_(owner_ ? other.bytes_ : std::span<std::byte>(owned_)),
      range_(other.range_) {
    other.owned_.clear();
    other.bytes_ = {};
}

Volume& Volume::operator=(const Volume& other) {
    if (this != &other) *this = Volume(other);
    return *this;
}

Volume& Volume::operator=(Volume&& other) noexcept {
    if (this == &other) return *this;
    dims_ = other.dims_;
    spacing_ = other.spacing_;
    type_ = other.type_;
    orientation_ = other.orientation_;
    owned_ = std::move(other.owned_);
    owner_ = std::move(other.owner_);
    bytes_ = owner_ ? other.bytes_ : std::span<std::byte>(owned_);
    range_ = other.range_;
    other.owned_.clear();
    other.bytes_ = {};
    return *this;
}

void Volume::set_spacing(Vec3f spacing) {
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(spacing[a]) || spacing[a] <= 0.f)
            throw Error("volume", str_cat("spacing ", spacing.x, " ", spacing.y, " ",
                                          spacing.z, " must be finite and positive"));
    spacing_ = spacing;
}

float Volume::value(int x, int y, int z) const {
    std::size_t i = index(x, y, z);
    return visit_voxel_type(type_, [&](auto t) { return float(data<decltype(t)>()[i]); });
}

void ValueRangeAccumulator::add(std::span<const std::byte> voxels, VoxelType type) {
    visit_voxel_type(type, [&](auto t) {
        using T = decltype(t);
        const T* v = reinterpret_cast<const T*>(voxels.data());
        const std::size_t n = voxels.size() / sizeof(T);
        if constexpr (std::is_integral_v<T>) {
            // Every integer is finite, and converting to float keeps the order: the
            // extremes in T, a loop that vectorises.
            if (n == 0) return;
            T lo = v[0], hi = v[0];
            for (std::size_t i = 1; i < n; ++i) {
                lo = std::min(lo, v[i]);
                hi = std::max(hi, v[i]);
            }
            lo_ = std::min(lo_, float(lo));
            hi_ = std::max(hi_, float(hi));
            return;
        }
        float lo = lo_, hi = hi_;
        for (std::size_t i = 0; i < n; ++i) {
            float f = float(v[i]);
            // NaN and infinities are skipped: an infinite range would make the presets,
            // histograms and lookup tables laid over it meaningless.
            if (!std::isfinite(f)) continue;
            if (f < lo) lo = f;
            if (f > hi) hi = f;
        }
        lo_ = lo;
        hi_ = hi;
    });
}

ValueRange ValueRangeAccumulator::range() const {
    if (lo_ > hi_) return {0.f, 0.f};  // empty or all NaN
    return {lo_, hi_};
}

void Volume::update_range() {
    ValueRangeAccumulator range;
    range.add(bytes_, type_);
    set_range(range);
}

}  // namespace volvis
