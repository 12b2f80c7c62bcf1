#include "volvis/sample/gradient_field.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "volvis/util/thread_pool.h"

namespace volvis {

GradientField::GradientField(const Volume& volume)
    : volume_(&volume),
      dims_(volume.dims()),
      inv_spacing_(Vec3f(1.f, 1.f, 1.f) / volume.spacing()) {
    const std::ptrdiff_t stride[3] = {1, dims_.x, std::ptrdiff_t(dims_.x) * dims_.y};
    for (int a = 0; a < 3; ++a) step_[a] = dims_[a] > 1 ? stride[a] : 0;
    // The largest magnitude in one pass over slabs of z planes on all cores, each
    // keeping its own largest: on large volumes this is the longest part of loading.
    std::vector<float> slab_max(std::size_t(std::max(dims_.z, 1)), 0.f);
    parallel_ranges(dims_.z, [&](int z0, int z1) {
        visit_voxel_type(volume.type(), [&](auto tag) {
            const auto* v = volume.data<decltype(tag)>();
            float max_squared = 0.f;
            for (int z = z0; z < z1; ++z)
                for (int y = 0; y < dims_.y; ++y)
                    for (int x = 0; x < dims_.x; ++x) {
                        simd::Float4 g = voxel_gradient(v, x, y, z);
                        max_squared = std::max(max_squared,
                                               g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
                    }
            slab_max[std::size_t(z0)] = max_squared;
        });
    });
    max_magnitude_ = std::sqrt(*std::max_element(slab_max.begin(), slab_max.end()));
}

template <typename T>
simd::Float4 GradientField::voxel_gradient(const T* v, int x, int y, int z) const {
    const int at[3] = {x, y, z};
    const std::ptrdiff_t voxel =
        x + std::ptrdiff_t(dims_.x) * (y + std::ptrdiff_t(dims_.y) * z);
    simd::Float4 g{0.f, 0.f, 0.f, 0.f};
    // Difference quotient along each axis: central inside, one-sided at the border, none
    // on a single voxel.
    for (int a = 0; a < 3; ++a) {
        const int i = at[a], n = dims_[a];
        const int lo = std::max(i - 1, 0), hi = std::min(i + 1, n - 1);
        if (hi == lo) continue;
        g[a] = (float(v[voxel + (hi - i) * step_[a]]) -
                float(v[voxel - (i - lo) * step_[a]])) /
               float(hi - lo) * inv_spacing_[a];
    }
    return g;
}

Vec3f GradientField::at(int x, int y, int z) const {
    simd::Float4 g = visit_voxel_type(volume_->type(), [&](auto tag) {
        return voxel_gradient(volume_->data<decltype(tag)>(), x, y, z);
    });
    return {g[0], g[1], g[2]};
}

template <typename F, typename I>
F GradientField::split(F p, int axis, I& cell) const {
    F clamped = simd::min(simd::max(p, F{} + 0.f), F{} + float(dims_[axis] - 1));
    const int last = std::max(dims_[axis] - 2, 0);
    if constexpr (std::is_same_v<F, float>) {
        cell = std::min(int(clamped), last);
        return clamped - float(cell);
    } else {
        cell = simd::min(simd::to_int(clamped), simd::splat(last));
        return clamped - simd::to_float(cell);
    }
}

template <typename T>
Vec3f GradientField::interpolate(const T* v, Vec3f p) const {
    using simd::Float4;
    int cx, cy, cz;
    const float fx = split(p.x, 0, cx), fy = split(p.y, 1, cy), fz = split(p.z, 2, cz);
    const std::ptrdiff_t dx = step_[0], dy = step_[1], dz = step_[2];
    const std::ptrdiff_t corner =
        cx + std::ptrdiff_t(dims_.x) * (cy + std::ptrdiff_t(dims_.y) * cz);
    // The gradients of the cell's corners, from voxel `corner` + `offset`, which is at
    // (x, y, z): where every difference of the cell is central, with the offsets known
    // here, so the voxels that two corners share are read once; else as at() computes
    // them. Both are (v[i+1] - v[i-1]) * (1/2 / spacing), the same to the bit.
    const bool central = cx >= 1 && cx + 2 < dims_.x && cy >= 1 && cy + 2 < dims_.y &&
                         cz >= 1 && cz + 2 < dims_.z;
    const Float4 half_inv_spacing{0.5f * inv_spacing_.x, 0.5f * inv_spacing_.y,
                                  0.5f * inv_spacing_.z, 0.f};
    auto gradient = [&](std::ptrdiff_t offset, int x, int y, int z) {
        if (!central)
            return voxel_gradient(v, std::min(x, dims_.x - 1), std::min(y, dims_.y - 1),
                                  std::min(z, dims_.z - 1));
        const T* at = v + (corner + offset);
        auto difference = [at](std::ptrdiff_t step) {
            return float(at[step]) - float(at[-step]);
        };
        return Float4{difference(dx), difference(dy), difference(dz), 0.f} *
               half_inv_spacing;
    };
    auto lerp = [](Float4 a, Float4 b, float t) { return a + t * (b - a); };
    const int x1 = cx + 1, y1 = cy + 1, z1 = cz + 1;
    Float4 c00 = lerp(gradient(0, cx, cy, cz), gradient(dx, x1, cy, cz), fx);
    Float4 c10 = lerp(gradient(dy, cx, y1, cz), gradient(dy + dx, x1, y1, cz), fx);
    Float4 c01 = lerp(gradient(dz, cx, cy, z1), gradient(dz + dx, x1, cy, z1), fx);
    Float4 c11 =
        lerp(gradient(dz + dy, cx, y1, z1), gradient(dz + dy + dx, x1, y1, z1), fx);
    Float4 g = lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
    return {g[0], g[1], g[2]};
}

Vec3f GradientField::interpolate(Vec3f p) const {
    return visit_voxel_type(volume_->type(), [&](auto tag) {
        return interpolate(volume_->data<decltype(tag)>(), p);
    });
}

template <simd::LaneOffsets Offsets, typename T>
simd::Vec3 GradientField::interpolate(const T* voxels, simd::Float x, simd::Float y,
                                      simd::Float z, simd::Mask active) const {
    using namespace simd;
    Int cx, cy, cz;
    Float fx = split(x, 0, cx), fy = split(y, 1, cy), fz = split(z, 2, cz);
    // Central differences at both corners of the cell along an axis need the voxels
    // one before and one after it.
    auto inside = [this](Int c, int axis) { return (c >= 1) & (c + 2 < dims_[axis]); };
    const Mask central = active & inside(cx, 0) & inside(cy, 1) & inside(cz, 2);
    simd::Vec3 g{splat(0.f), splat(0.f), splat(0.f)};
    if (any(central)) {
        const std::int32_t sy = std::int32_t(step_[1]), sz = std::int32_t(step_[2]);
        // The 4^3 voxels from one before the cell, read as rows along x; other lanes
        // read the rows at the origin, which exist (the volume is 4 voxels wide at
        // least where any lane is central).
        Offsets corner;
        if constexpr (std::is_same_v<Offsets, Int>)
            corner = select(central, (cx - 1) + (cy - 1) * sy + (cz - 1) * sz, splat(0));
        else
            corner = select(
                central,
                widen(cx - 1) + widen(cy - 1) * step_[1] + widen(cz - 1) * step_[2],
                Long{});
        // Per tap 0..3 along an axis: the tri-linear weight, and the weight of the
        // interpolated central difference (v[i + 1] - v[i - 1]) / 2.
        auto weights = [](Float f, Float lerp[4], Float difference[4]) {
            lerp[0] = lerp[3] = splat(0.f), lerp[1] = 1.f - f, lerp[2] = f;
            difference[0] = -0.5f * lerp[1], difference[1] = -0.5f * f;
            difference[2] = 0.5f * lerp[1], difference[3] = 0.5f * f;
        };
        Float lx[4], dx[4], ly[4], dy[4], lz[4], dz[4];
        weights(fx, lx, dx);
        weights(fy, ly, dy);
        weights(fz, lz, dz);
        // Unrolled, the weights and sums stay in registers and the rows' cases are
        // known where they are compiled.
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k)
#pragma GCC unroll 4
            for (int j = 0; j < 4; ++j) {
                const bool inner_y = j == 1 || j == 2, inner_z = k == 1 || k == 2;
                if (!inner_y && !inner_z) continue;  // no weight on the edge rows
                // The x difference reads the four voxels of the cell's inner rows; the y
                // and z differences the two of the cell's own column in all of them.
                // The row's offset moves the base, not the lanes' offsets, which are then
                // the same for every row and taken out of the vector once.
                const T* row_base = voxels + (j * sy + k * sz);
                Float row[4];
                if (inner_y && inner_z)
                    load_lane_quads(row_base, corner, row);
                else
                    load_lane_pairs(row_base + 1, corner, row[1], row[2]);
                Float along_x = lx[1] * row[1] + lx[2] * row[2];
                if (inner_y && inner_z)
                    g.x += (ly[j] * lz[k]) * (dx[0] * row[0] + dx[1] * row[1] +
                                              dx[2] * row[2] + dx[3] * row[3]);
                if (inner_z) g.y += (dy[j] * lz[k]) * along_x;
                if (inner_y) g.z += (ly[j] * dz[k]) * along_x;
            }
        auto kept = [central](Float v) { return select(central, v, splat(0.f)); };
        g = {kept(g.x * inv_spacing_.x), kept(g.y * inv_spacing_.y),
             kept(g.z * inv_spacing_.z)};
    }
    const Mask from_field = active & ~central;
    if (none(from_field)) return g;
    for (int i = 0; i < kLanes; ++i) {
        if (!from_field[i]) continue;
        Vec3f lane = interpolate(voxels, Vec3f{x[i], y[i], z[i]});
        g.x[i] = lane.x, g.y[i] = lane.y, g.z[i] = lane.z;
    }
    return g;
}

template simd::Vec3 GradientField::interpolate<simd::Int>(const std::uint8_t*,
                                                          simd::Float, simd::Float,
                                                          simd::Float, simd::Mask) const;
template simd::Vec3 GradientField::interpolate<simd::Int>(const std::uint16_t*,
                                                          simd::Float, simd::Float,
                                                          simd::Float, simd::Mask) const;
template simd::Vec3 GradientField::interpolate<simd::Int>(const std::int16_t*,
                                                          simd::Float, simd::Float,
                                                          simd::Float, simd::Mask) const;
template simd::Vec3 GradientField::interpolate<simd::Int>(const float*, simd::Float,
                                                          simd::Float, simd::Float,
                                                          simd::Mask) const;
template simd::Vec3 GradientField::interpolate<simd::Long>(const std::uint8_t*,
                                                           simd::Float, simd::Float,
                                                           simd::Float, simd::Mask) const;
template simd::Vec3 GradientField::interpolate<simd::Long>(const std::uint16_t*,
                                                           simd::Float, simd::Float,
                                                           simd::Float, simd::Mask) const;
template simd::Vec3 GradientField::interpolate<simd::Long>(const std::int16_t*,
                                                           simd::Float, simd::Float,
                                                           simd::Float, simd::Mask) const;
template simd::Vec3 GradientField::interpolate<simd::Long>(const float*, simd::Float,
                                                           simd::Float, simd::Float,
                                                           simd::Mask) const;

}  // namespace volvis
