#include "volvis/sample/gradient_field.h"

#include <algorithm>
#include <cmath>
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
                    max_squared = std::max(max_squared, row_max_squared(v, y, z));
            slab_max[std::size_t(z0)] = max_squared;
        });
    });
    max_magnitude_ = std::sqrt(*std::max_element(slab_max.begin(), slab_max.end()));
}

namespace {

// The squared length of a gradient: one expression for the scalar and the vector
// voxels, so that both round alike.
template <typename F>
F squared_length(F x, F y, F z) {
    return x * x + y * y + z * z;
}

// kLanes consecutive 8- or 16-bit voxels as 32-bit integers: one widening load where
// the instructions exist. (GCC turns the generic conversion of narrow integers into
// byte extractions, lane by lane.)
template <typename T>
simd::Int load_ints(const T* v) {
    [[maybe_unused]] constexpr bool kSigned = std::is_signed_v<T>;
#if defined(__AVX512F__)
    // The zero-masking forms with every lane set: GCC 12 warns of the plain forms'
    // undefined source register (-Wmaybe-uninitialized).
    constexpr __mmask16 kAll = 0xffff;
    if constexpr (sizeof(T) == 1) {
        const __m128i raw = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v));
        return simd::Int(kSigned ? _mm512_maskz_cvtepi8_epi32(kAll, raw)
                                 : _mm512_maskz_cvtepu8_epi32(kAll, raw));
    } else {
        const __m256i raw = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v));
        return simd::Int(kSigned ? _mm512_maskz_cvtepi16_epi32(kAll, raw)
                                 : _mm512_maskz_cvtepu16_epi32(kAll, raw));
    }
#elif defined(__AVX2__)
    if constexpr (sizeof(T) == 1) {
        const __m128i raw = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(v));
        return simd::Int(kSigned ? _mm256_cvtepi8_epi32(raw) : _mm256_cvtepu8_epi32(raw));
    } else {
        const __m128i raw = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v));
        return simd::Int(kSigned ? _mm256_cvtepi16_epi32(raw)
                                 : _mm256_cvtepu16_epi32(raw));
    }
#else
    simd::Int row;
    for (int lane = 0; lane < simd::kLanes; ++lane) row[lane] = std::int32_t(v[lane]);
    return row;
#endif
}

// a[i] - b[i] for kLanes consecutive voxels, as floats: float(a[i]) - float(b[i]). For
// 8- and 16-bit voxels that is the difference taken in integers, where it is exact,
// and converted once.
template <typename T>
simd::Float difference(const T* a, const T* b) {
    if constexpr (std::is_integral_v<T> && sizeof(T) <= 2) {
        return simd::to_float(load_ints(a) - load_ints(b));
    } else {
        simd::Float d;
        for (int lane = 0; lane < simd::kLanes; ++lane)
            d[lane] = float(a[lane]) - float(b[lane]);
        return d;
    }
}

}  // namespace

template <typename T>
float GradientField::row_max_squared(const T* v, int y, int z) const {
    float max_squared = 0.f;
    auto voxel = [&](int x) {
        const simd::Float4 g = voxel_gradient(v, x, y, z);
        max_squared = std::max(max_squared, squared_length(g[0], g[1], g[2]));
    };
    // Inside the volume every difference is central: kLanes voxels at a time with the
    // arithmetic of voxel_gradient() (its division by hi - lo is the one by 2 here), the
    // row's last vector overlapping the one before it (a maximum may take a voxel
    // twice), the voxels at the faces and the rows too short for a vector one by one.
    int x = 0;
    if (y > 0 && y < dims_.y - 1 && z > 0 && z < dims_.z - 1 &&
        dims_.x - 2 >= simd::kLanes) {
        voxel(x++);
        const std::ptrdiff_t sy = step_[1], sz = step_[2];
        const T* row = v + std::ptrdiff_t(dims_.x) * (y + std::ptrdiff_t(dims_.y) * z);
        simd::Float lanes_max = simd::splat(0.f);
        for (const int last = dims_.x - 1 - simd::kLanes; x <= last;
             x = x < last ? std::min(x + simd::kLanes, last) : last + 1) {
            const T* at = row + x;
            const simd::Float gx = difference(at + 1, at - 1) / 2.f * inv_spacing_.x,
                              gy = difference(at + sy, at - sy) / 2.f * inv_spacing_.y,
                              gz = difference(at + sz, at - sz) / 2.f * inv_spacing_.z;
            lanes_max = simd::max(lanes_max, squared_length(gx, gy, gz));
        }
        for (int lane = 0; lane < simd::kLanes; ++lane)
            max_squared = std::max(max_squared, lanes_max[lane]);
        x = dims_.x - 1;
    }
    for (; x < dims_.x; ++x) voxel(x);
    return max_squared;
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
    int cell[3];
    const float fx = split(p.x, 0, cell[0]), fy = split(p.y, 1, cell[1]),
                fz = split(p.z, 2, cell[2]);
    // Per axis, for the cell's lower and upper corner: the corner's offset from the
    // lower one, those of the voxels its difference takes (one before and one after it,
    // or the corner itself at a face) and the difference's factor, 1 / their distance /
    // spacing. (d / 2) / spacing, which at() computes, and d * (1/2 / spacing) are the
    // same float, so the gradients are at()'s (but where the compiler fuses their
    // scaling into the interpolation's multiply-adds).
    struct Corner {
        std::ptrdiff_t offset, before, after;
        float scale;
    };
    Corner corners[3][2];
    for (int a = 0; a < 3; ++a)
        for (int o = 0; o < 2; ++o) {
            const int i = std::min(cell[a] + o, dims_[a] - 1);
            const int lo = std::max(i - 1, 0), hi = std::min(i + 1, dims_[a] - 1);
            corners[a][o] = {o * step_[a], (i - lo) * step_[a], (hi - i) * step_[a],
                             hi == lo ? 0.f : inv_spacing_[a] / float(hi - lo)};
        }
    const std::ptrdiff_t lower =
        cell[0] + std::ptrdiff_t(dims_.x) * (cell[1] + std::ptrdiff_t(dims_.y) * cell[2]);
    // Where every difference of the cell is central (most cells), the offsets are the
    // same for all corners, and written so the voxels that two corners share are read
    // once.
    const bool central = cell[0] >= 1 && cell[0] + 2 < dims_.x && cell[1] >= 1 &&
                         cell[1] + 2 < dims_.y && cell[2] >= 1 && cell[2] + 2 < dims_.z;
    const std::ptrdiff_t dx = step_[0], dy = step_[1], dz = step_[2];
    const Float4 half_inv_spacing{corners[0][0].scale, corners[1][0].scale,
                                  corners[2][0].scale, 0.f};
    auto gradient = [&](int ox, int oy, int oz) {
        if (central) {
            const T* at = v + (lower + ox * dx + oy * dy + oz * dz);
            auto difference = [at](std::ptrdiff_t step) {
                return float(at[step]) - float(at[-step]);
            };
            return Float4{difference(dx), difference(dy), difference(dz), 0.f} *
                   half_inv_spacing;
        }
        const Corner &x = corners[0][ox], &y = corners[1][oy], &z = corners[2][oz];
        const T* at = v + (lower + x.offset + y.offset + z.offset);
        auto difference = [at](const Corner& c) {
            return (float(at[c.after]) - float(at[-c.before])) * c.scale;
        };
        return Float4{difference(x), difference(y), difference(z), 0.f};
    };
    auto lerp = [](Float4 a, Float4 b, float t) { return a + t * (b - a); };
    Float4 c00 = lerp(gradient(0, 0, 0), gradient(1, 0, 0), fx);
    Float4 c10 = lerp(gradient(0, 1, 0), gradient(1, 1, 0), fx);
    Float4 c01 = lerp(gradient(0, 0, 1), gradient(1, 0, 1), fx);
    Float4 c11 = lerp(gradient(0, 1, 1), gradient(1, 1, 1), fx);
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
        // The tri-linear weights of the cell's lower and upper corner along each axis.
        const Float ux = 1.f - fx, uy = 1.f - fy, uz = 1.f - fz;
        auto row = [&](int j, int k) { return voxels + (j * sy + k * sz); };
        // The cell's four inner rows along x (y and z at the cell's corners), four
        // voxels each, from one before the cell to one after it.
        Float inner[2][2][4];
#pragma GCC unroll 2
        for (int k = 0; k < 2; ++k)
#pragma GCC unroll 2
            for (int j = 0; j < 2; ++j)
                load_lane_quads(row(j + 1, k + 1), corner, inner[k][j]);
                // Each component interpolates the central differences v[i + 1] - v[i - 1] of the
                // cell's corners, subtracted before they are weighted, so that wherever the
                // voxels are equal (a plateau) the gradient is exactly 0 rather than the
                // rounding residue of weighted voxels that cancel.
#pragma GCC unroll 2
        for (int k = 0; k < 2; ++k)
#pragma GCC unroll 2
            for (int j = 0; j < 2; ++j) {
                const Float* r = inner[k][j];
                g.x += ((j ? fy : uy) * (k ? fz : uz)) *
                       (ux * (r[2] - r[0]) + fx * (r[3] - r[1]));
            }
        // Along y and z, the voxels of the cell's own columns in the rows before and
        // after the inner ones; along_x() interpolates their differences along x.
        auto along_x = [&](const Float lower[2], const Float before[2],
                           const Float upper[2], const Float after[2], Float u, Float f) {
            return ux * (u * (upper[0] - before[0]) + f * (after[0] - lower[0])) +
                   fx * (u * (upper[1] - before[1]) + f * (after[1] - lower[1]));
        };
#pragma GCC unroll 2
        for (int k = 0; k < 2; ++k) {
            Float before[2], after[2];
            load_lane_pairs(row(0, k + 1) + 1, corner, before[0], before[1]);
            load_lane_pairs(row(3, k + 1) + 1, corner, after[0], after[1]);
            g.y += (k ? fz : uz) *
                   along_x(inner[k][0] + 1, before, inner[k][1] + 1, after, uy, fy);
        }
#pragma GCC unroll 2
        for (int j = 0; j < 2; ++j) {
            Float before[2], after[2];
            load_lane_pairs(row(j + 1, 0) + 1, corner, before[0], before[1]);
            load_lane_pairs(row(j + 1, 3) + 1, corner, after[0], after[1]);
            g.z += (j ? fy : uy) *
                   along_x(inner[0][j] + 1, before, inner[1][j] + 1, after, uz, fz);
        }
        auto kept = [central](Float v) { return select(central, v, splat(0.f)); };
        g = {kept(g.x * (0.5f * inv_spacing_.x)), kept(g.y * (0.5f * inv_spacing_.y)),
             kept(g.z * (0.5f * inv_spacing_.z))};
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
