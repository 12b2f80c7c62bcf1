#include "volvis/sample/gradient_field.h"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

template <typename T>
void compute_gradients(const Volume& volume, LargeArray<Vec3f>& out, int z_begin,
                       int z_end) {
    const T* v = volume.data<T>();
    Vec3i d = volume.dims();
    Vec3f inv_spacing = Vec3f(1.f, 1.f, 1.f) / volume.spacing();
    std::ptrdiff_t sy = d.x, sz = std::ptrdiff_t(d.x) * d.y;
    // Difference quotient along one axis: central inside, one-sided at the border.
    auto diff = [&](std::ptrdiff_t at, int i, int n, std::ptrdiff_t stride) {
        int lo = std::max(i - 1, 0), hi = std::min(i + 1, n - 1);
        if (hi == lo) return 0.f;
        return (float(v[at + (hi - i) * stride]) - float(v[at - (i - lo) * stride])) /
               float(hi - lo);
    };
    for (int z = z_begin; z < z_end; ++z)
        for (int y = 0; y < d.y; ++y)
            for (int x = 0; x < d.x; ++x) {
                std::ptrdiff_t at = x + sy * y + sz * z;
                out[at] = Vec3f(diff(at, x, d.x, 1), diff(at, y, d.y, sy),
                                diff(at, z, d.z, sz)) *
                          inv_spacing;
            }
}

}  // namespace

GradientField::GradientField(const Volume& volume)
    : dims_(volume.dims()),
      inv_spacing_(Vec3f(1.f, 1.f, 1.f) / volume.spacing()),
      gradients_(volume.voxel_count() + 1) {
    const std::ptrdiff_t stride[3] = {1, dims_.x, std::ptrdiff_t(dims_.x) * dims_.y};
    for (int a = 0; a < 3; ++a) step_[a] = dims_[a] > 1 ? stride[a] : 0;
    // Slabs of z planes on all cores: this runs once per volume but on large volumes it
    // is the longest part of loading.
    parallel_ranges(dims_.z, [&](int z0, int z1) {
        visit_voxel_type(volume.type(), [&](auto tag) {
            compute_gradients<decltype(tag)>(volume, gradients_, z0, z1);
        });
    });
    float max_squared = 0.f;
    for (const Vec3f& g : gradients_) max_squared = std::max(max_squared, dot(g, g));
    max_magnitude_ = std::sqrt(max_squared);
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

simd::Float4 GradientField::interpolate_cell(std::ptrdiff_t corner, float fx, float fy,
                                             float fz) const {
    const float* c = &gradients_[std::size_t(corner)].x;
    auto at = [c](std::ptrdiff_t voxel) {
        simd::Float4 g;
        std::memcpy(&g, c + 3 * voxel, sizeof g);
        return g;
    };
    auto lerp = [](simd::Float4 a, simd::Float4 b, float t) { return a + t * (b - a); };
    const std::ptrdiff_t dx = step_[0], dy = step_[1], dz = step_[2];
    simd::Float4 c00 = lerp(at(0), at(dx), fx), c10 = lerp(at(dy), at(dy + dx), fx);
    simd::Float4 c01 = lerp(at(dz), at(dz + dx), fx),
                 c11 = lerp(at(dz + dy), at(dz + dy + dx), fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

Vec3f GradientField::interpolate(Vec3f p) const {
    int cx, cy, cz;
    float fx = split(p.x, 0, cx), fy = split(p.y, 1, cy), fz = split(p.z, 2, cz);
    simd::Float4 g = interpolate_cell(
        cx + std::ptrdiff_t(dims_.x) * (cy + std::ptrdiff_t(dims_.y) * cz), fx, fy, fz);
    return {g[0], g[1], g[2]};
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
        Vec3f lane = interpolate(Vec3f{x[i], y[i], z[i]});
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

static_assert(sizeof(Vec3f) == 3 * sizeof(float), "gradients are read as float triples");

}  // namespace volvis
