// Reconstruction filters: the value of a volume at a continuous position in index space
// (voxel centres at integer coordinates). Each filter is a small value type built once
// per frame for one voxel type, so the per-sample code has no branches on settings.
//
// Every filter is defined up to the border of the volume by clamping voxel indices, so a
// position anywhere in [0, dims - 1] has a value and there is no dark rim.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "volvis/sample/shared_footprint.h"
#include "volvis/sample/voxel_pairs.h"
#include "volvis/util/force_inline.h"
#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

// Index arithmetic shared by the filters.
struct Grid {
    Vec3i dims;
    // The lower corner of the last tri-linear cell: dims - 2, so that the upper corner
    // exists (0 along an axis of one voxel).
    Vec3i last_cell;
    std::ptrdiff_t stride_y, stride_z;

    explicit Grid(Vec3i d)
        : dims(d),
          last_cell(std::max(d.x - 2, 0), std::max(d.y - 2, 0), std::max(d.z - 2, 0)),
          stride_y(d.x),
          stride_z(std::ptrdiff_t(d.x) * d.y) {}
    std::ptrdiff_t offset(int x, int y, int z) const {
        return x + stride_y * y + stride_z * z;
    }
    // From a tri-linear cell's lower corner to its upper one along `axis`, in voxels:
    // the neighbour's, or 0 along an axis of a single voxel, whose cells are flat.
    std::ptrdiff_t upper_corner(int axis) const {
        const std::ptrdiff_t stride[3] = {1, stride_y, stride_z};
        return dims[axis] > 1 ? stride[axis] : 0;
    }
    int clamp(int i, int axis) const { return std::clamp(i, 0, dims[axis] - 1); }

    // Coordinate p clamped into the volume along `axis`, and the tri-linear cell (its
    // lower corner) that a clamped coordinate lies in: LinearFilter reconstructs from
    // that cell's corners, nearest reconstruction takes one of them, and tri-cubic
    // reconstruction reads them and one voxel more on every side.
    float clamped(float p, int axis) const {
        return std::clamp(p, 0.f, float(dims[axis] - 1));
    }
    simd::Float clamped(simd::Float p, int axis) const {
        return simd::min(simd::max(p, simd::splat(0.f)),
                         simd::splat(float(dims[axis] - 1)));
    }
    int linear_cell(float clamped, int axis) const {
        return std::min(int(clamped), last_cell[axis]);
    }
    simd::Int linear_cell(simd::Float clamped, int axis) const {
        return simd::min(simd::to_int(clamped),
                         simd::splat(std::int32_t(last_cell[axis])));
    }
    // The lanes' offsets of the voxels (x, y, z), in 32 or 64 bits (simd::Int or Long).
    template <simd::LaneOffsets Offsets>
    Offsets offsets(simd::Int x, simd::Int y, simd::Int z) const {
        if constexpr (std::is_same_v<Offsets, simd::Int>)
            return x + y * std::int32_t(stride_y) + z * std::int32_t(stride_z);
        else
            return simd::widen(x) + simd::widen(y) * stride_y + simd::widen(z) * stride_z;
    }
};

// Whether every voxel offset of a volume of `dims`, with a margin of a slice for the
// rows that prefetching forms beyond the last one, fits 32-bit lanes: the packet filters
// then take simd::Int offsets, else simd::Long ones.
inline bool packet_offsets_fit(Vec3i dims) {
    return std::int64_t(dims.x) * dims.y * (std::int64_t(dims.z) + 3) <=
           std::int64_t(INT32_MAX);
}

// Offsets: the lanes' voxel offsets, simd::Int or, for volumes past packet_offsets_fit(),
// simd::Long (the same for every filter).
template <typename T, typename Offsets = simd::Int>
class NearestFilter {
    static_assert(simd::LaneOffsets<Offsets>);

  public:
    using LaneOffsets = Offsets;
    NearestFilter(const T* data, Vec3i dims) : data_(data), grid_(dims) {}

    float operator()(Vec3f p) const {
        int x = grid_.clamp(int(std::lround(p.x)), 0);
        int y = grid_.clamp(int(std::lround(p.y)), 1);
        int z = grid_.clamp(int(std::lround(p.z)), 2);
        return float(data_[grid_.offset(x, y, z)]);
    }

    // A packet's samples at once, each the value the scalar call gives: on the clamped
    // position, rounding half up is what lround does for it. Inlined: the integrators
    // run faster with it in their loops (the nearest-filter cases of `volvis bench`).
    VOLVIS_FORCE_INLINE simd::Float operator()(simd::Float x, simd::Float y,
                                               simd::Float z) const {
        auto voxel = [&](simd::Float p, int axis) {
            return simd::to_int(grid_.clamped(p, axis) + 0.5f);
        };
        const Offsets offset =
            grid_.offsets<Offsets>(voxel(x, 0), voxel(y, 1), voxel(z, 2));
        return simd::load_lanes(data_, offset);
    }

    // The voxels it reconstructs.
    const T* data() const { return data_; }

  private:
    const T* data_;
    Grid grid_;
};

template <typename T, typename Offsets = simd::Int>
class LinearFilter {
    static_assert(simd::LaneOffsets<Offsets>);

  public:
    using LaneOffsets = Offsets;
    // With `pairs` (the volume's VoxelPairs, or null) the packets read their cells from
    // the pairs.
    LinearFilter(const T* data, Vec3i dims, const VoxelPairs* pairs = nullptr)
        : data_(data), grid_(dims) {
        // The lower corner is clamped to dims - 2 (Grid::linear_cell), so the upper corner
        // always exists and its offsets are constants (0 along an axis with a single
        // voxel).
        dx_ = grid_.upper_corner(0);
        dy_ = grid_.upper_corner(1);
        dz_ = grid_.upper_corner(2);
        if constexpr (kHasVoxelPairs<T>)
            if (pairs) pairs_ = pairs->words<T>();
    }

    float operator()(Vec3f p) const {
        int x, y, z;
        float fx = split(p.x, 0, x), fy = split(p.y, 1, y), fz = split(p.z, 2, z);
        const T* c = data_ + grid_.offset(x, y, z);
        float c00 = lerp(float(c[0]), float(c[dx_]), fx);
        float c10 = lerp(float(c[dy_]), float(c[dy_ + dx_]), fx);
        float c01 = lerp(float(c[dz_]), float(c[dz_ + dx_]), fx);
        float c11 = lerp(float(c[dz_ + dy_]), float(c[dz_ + dy_ + dx_]), fx);
        return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
    }

    // A packet's samples at once, lane i at (x[i], y[i], z[i]), each the value the scalar
    // call gives. Out of line: inlined
    // into the integrators' sample loops it makes their frames slower (the MIP cases of
    // `volvis bench`).
    [[gnu::noinline]] simd::Float operator()(simd::Float x, simd::Float y,
                                             simd::Float z) const {
        simd::Int cx, cy, cz;
        simd::Float fx = split(x, 0, cx), fy = split(y, 1, cy), fz = split(z, 2, cz);
        const Offsets c = grid_.offsets<Offsets>(cx, cy, cz);
        if constexpr (kHasVoxelPairs<T>)
            if (pairs_) return from_pairs(c, fx, fy, fz);
        // Each edge along x: its two voxels are neighbours in memory unless the volume is
        // one voxel wide.
        auto edge = [&](std::ptrdiff_t d) {
            simd::Float a, b;
            if (dx_ == 1)
                simd::load_lane_pairs(data_ + d, c, a, b);
            else
                a = b = simd::load_lanes(data_ + d, c);
            return lerp(a, b, fx);
        };
        simd::Float c00 = edge(0), c10 = edge(dy_), c01 = edge(dz_),
                    c11 = edge(dz_ + dy_);
        return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
    }

    // The voxels it reconstructs.
    const T* data() const { return data_; }
    // The pairs its packets read the voxels from, or null where they read data().
    const void* pairs() const { return pairs_; }

  private:
    template <typename V>
    static V lerp(V a, V b, V t) {
        return a + t * (b - a);
    }
    // The packet's samples from the pairs: per lane the cell's rows at y and y + 1, each
    // one load of the corners (x, z), (x, z + 1), (x + 1, z), (x + 1, z + 1) (32 bits of
    // 8-bit voxels, 64 of 16-bit ones), combined in the order of the four edges of
    // operator(), so that the values are the same.
    simd::Float from_pairs(Offsets c, simd::Float fx, simd::Float fy,
                           simd::Float fz) const {
        using namespace simd;
        alignas(sizeof(Offsets)) LaneOffset<Offsets> at[kLanes];
        std::memcpy(at, &c, sizeof at);
        // Edges (z, z + 1) along x of the row at offset d.
        auto row = [&](std::ptrdiff_t d, Float& lower, Float& upper) {
            if constexpr (sizeof(T) == 1) {
                Int w;
                load_lane_words<std::uint32_t>(pairs_ + d, at, &w);
                lower = lerp(voxel_in_words<T>(w, 0), voxel_in_words<T>(w, 2), fx);
                upper = lerp(voxel_in_words<T>(w, 1), voxel_in_words<T>(w, 3), fx);
            } else {
                // The first half of the lanes in w[0], the second in w[1], two 32-bit
                // halves each: the even ones hold (x, z) and (x, z + 1), the odd ones
                // those of x + 1.
                Int w[2];
                insert_lane_qwords(pairs_ + d, at, w);
                const Int x0 = shuffle_by<even_lane>(w[0], w[1]),
                          x1 = shuffle_by<odd_lane>(w[0], w[1]);
                lower = lerp(voxel_in_words<T>(x0, 0), voxel_in_words<T>(x1, 0), fx);
                upper = lerp(voxel_in_words<T>(x0, 1), voxel_in_words<T>(x1, 1), fx);
            }
        };
        Float c00, c01, c10, c11;
        row(0, c00, c01);
        row(dy_, c10, c11);
        return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
    }
    static float lerp(float a, float b, float t) { return a + t * (b - a); }
    // Splits coordinate p into a clamped cell index and the fraction within that cell.
    float split(float p, int axis, int& cell) const {
        float clamped = grid_.clamped(p, axis);
        cell = grid_.linear_cell(clamped, axis);
        return clamped - float(cell);
    }
    simd::Float split(simd::Float p, int axis, simd::Int& cell) const {
        simd::Float clamped = grid_.clamped(p, axis);
        cell = grid_.linear_cell(clamped, axis);
        return clamped - simd::to_float(cell);
    }

    const T* data_;
    Grid grid_;
    std::ptrdiff_t dx_, dy_, dz_;
    const VoxelPair<T>* pairs_ = nullptr;
};

// The Keys (1981) cubic convolution kernel with parameter a, and its derivative.
struct KeysKernel {
    float a = -0.75f;

    float operator()(float t) const {
        t = std::abs(t);
        if (t < 1.f) return ((a + 2.f) * t - (a + 3.f)) * t * t + 1.f;
        if (t < 2.f) return ((a * t - 5.f * a) * t + 8.f * a) * t - 4.f * a;
        return 0.f;
    }
    float derivative(float t) const {
        float s = t < 0.f ? -1.f : 1.f;
        t = std::abs(t);
        if (t < 1.f) return s * (3.f * (a + 2.f) * t - 2.f * (a + 3.f)) * t;
        if (t < 2.f) return s * ((3.f * a * t - 10.f * a) * t + 8.f * a);
        return 0.f;
    }
    // The four weights for taps at cell - 1 .. cell + 2 when the position is cell + f,
    // f in [0, 1]. The taps lie at distances f + 1, f, 1 - f and 2 - f, on the kernel's
    // outer, inner, inner and outer piece, so no distance needs a branch.
    template <typename F>  // float, or simd::Float for kLanes fractions at once
    void weights(F f, F w[4]) const {
        auto inner = [this](F t) { return ((a + 2.f) * t - (a + 3.f)) * t * t + 1.f; };
        auto outer = [this](F t) {
            return ((a * t - 5.f * a) * t + 8.f * a) * t - 4.f * a;
        };
        w[0] = outer(f + 1.f);
        w[1] = inner(f);
        w[2] = inner(1.f - f);
        w[3] = outer(2.f - f);
    }
    void derivative_weights(float f, float w[4]) const {
        // d/dp of kernel(p - tap) for taps at -1, 0, 1, 2 relative to the cell.
        w[0] = derivative(f + 1.f);
        w[1] = derivative(f);
        w[2] = derivative(f - 1.f);
        w[3] = derivative(f - 2.f);
    }
};

template <typename T, typename Offsets = simd::Int>
class CubicFilter {
    static_assert(simd::LaneOffsets<Offsets>);

  public:
    using LaneOffsets = Offsets;
    CubicFilter(const T* data, Vec3i dims, float a = -0.75f)
        : data_(data), grid_(dims), kernel_{a} {}

    float operator()(Vec3f p) const {
        Vec3i cell;
        Vec3f f = locate(p, cell);
        float wx[4], wy[4], wz[4];
        kernel_.weights(f.x, wx);
        kernel_.weights(f.y, wy);
        kernel_.weights(f.z, wz);
        if (interior(cell)) return convolve_interior(corner(cell), wx, wy, wz);
        return convolve(clamped_taps(cell), wx, wy, wz);
    }

    // A packet's samples at once, each the value the scalar call gives (to the rounding of
    // the multiply-adds, which the compiler may fuse differently). Where the footprints
    // lie inside the volume and close together, as a packet's samples at one step do,
    // SharedFootprint reads them at once. Else, where a footprint lies inside the
    // volume, each of its 16 rows of four voxels is read for all lanes at once (one
    // load per lane); either way the rows are weighted as convolve_interior() does.
    // Lanes at the border take the scalar path, but for those outside `wanted`, whose
    // value is then some finite number: a packet's lanes that take no sample (rays that
    // missed the volume, have ended or start later) mostly lie at its border, and their
    // scalar samples would cost about as much as the whole packet's (the tri-cubic MIP
    // cases of `volvis bench` gain most from leaving them out).
    simd::Float operator()(simd::Float x, simd::Float y, simd::Float z,
                           simd::Mask wanted = simd::splat(-1)) const {
        using namespace simd;
        Int cx, cy, cz;
        Float fx = locate(x, 0, cx), fy = locate(y, 1, cy), fz = locate(z, 2, cz);
        Float wx[4], wy[4], wz[4];
        kernel_.weights(fx, wx);
        kernel_.weights(fy, wy);
        kernel_.weights(fz, wz);
        auto inside = [](Int c, int size) { return (c >= 1) & (c + 2 < size); };
        Mask interior = inside(cx, grid_.dims.x) & inside(cy, grid_.dims.y) &
                        inside(cz, grid_.dims.z);
        // Weights the 16 rows of four voxels, row(j, k, voxels) giving row j of slice k
        // of each lane's footprint. Unrolled, the weights stay in registers.
        auto convolve_rows = [&](auto&& row) VOLVIS_FORCE_INLINE {
            Float columns[4] = {};
#pragma GCC unroll 4
            for (int k = 0; k < 4; ++k)
#pragma GCC unroll 4
                for (int j = 0; j < 4; ++j) {
                    Float voxels[4];
                    row(j, k, voxels);
                    Float w = wy[j] * wz[k];
                    for (int c = 0; c < 4; ++c) columns[c] += w * voxels[c];
                }
            return wx[0] * columns[0] + wx[1] * columns[1] + wx[2] * columns[2] +
                   wx[3] * columns[3];
        };
        if constexpr (SharedFootprint<T>::kSupported) {
            SharedFootprint<T> block;
            if (block.load(data_, grid_.dims, grid_.stride_y, grid_.stride_z, cx, cy, cz,
                           wanted, interior))
                return convolve_rows(
                    [&](int j, int k, Float voxels[4])
                        VOLVIS_FORCE_INLINE { block.row(j, k, voxels); });
        }
        Float v = splat(0.f);
        if (any(interior)) {
            // Border lanes read the footprint at the origin instead, which exists: a lane
            // is interior only if the volume is at least 4 voxels wide along each axis.
            const std::int32_t sy = std::int32_t(grid_.stride_y),
                               sz = std::int32_t(grid_.stride_z);
            const Offsets corner = select(
                interior, grid_.offsets<Offsets>(cx - 1, cy - 1, cz - 1), Offsets{});
            // A row's offset moves the base, not the lanes' offsets, which are then the
            // same for all sixteen rows and taken out of the vector once.
            v = convolve_rows([&](int j, int k, Float voxels[4]) VOLVIS_FORCE_INLINE {
                load_lane_quads(data_ + (k * sz + j * sy), corner, voxels);
            });
        }
        const Mask border = wanted & ~interior;
        if (none(border)) return v;
        for (int i = 0; i < kLanes; ++i) {
            if (!border[i]) continue;
            float lx[4] = {wx[0][i], wx[1][i], wx[2][i], wx[3][i]};
            float ly[4] = {wy[0][i], wy[1][i], wy[2][i], wy[3][i]};
            float lz[4] = {wz[0][i], wz[1][i], wz[2][i], wz[3][i]};
            v[i] = convolve(clamped_taps({cx[i], cy[i], cz[i]}), lx, ly, lz);
        }
        return v;
    }

    // The gradient of the cubic reconstruction itself, in data units per voxel.
    Vec3f gradient(Vec3f p) const {
        Vec3i cell;
        Vec3f f = locate(p, cell);
        Taps t = clamped_taps(cell);
        float wx[4], wy[4], wz[4], dx[4], dy[4], dz[4];
        kernel_.weights(f.x, wx);
        kernel_.weights(f.y, wy);
        kernel_.weights(f.z, wz);
        kernel_.derivative_weights(f.x, dx);
        kernel_.derivative_weights(f.y, dy);
        kernel_.derivative_weights(f.z, dz);
        return {convolve(t, dx, wy, wz), convolve(t, wx, dy, wz),
                convolve(t, wx, wy, dz)};
    }

    // The voxels it reconstructs.
    const T* data() const { return data_; }

  private:
    struct Taps {
        std::ptrdiff_t x[4], y[4], z[4];  // clamped offsets along each axis
    };

    // The cell holding p, clamped to the volume, and the fraction of p within it.
    Vec3f locate(Vec3f p, Vec3i& cell) const {
        Vec3f f;
        for (int a = 0; a < 3; ++a) {
            float clamped = std::clamp(p[a], 0.f, float(grid_.dims[a] - 1));
            cell[a] = int(clamped);
            f[a] = clamped - float(cell[a]);
        }
        return f;
    }

    simd::Float locate(simd::Float p, int axis, simd::Int& cell) const {
        simd::Float clamped = simd::min(simd::max(p, simd::splat(0.f)),
                                        simd::splat(float(grid_.dims[axis] - 1)));
        cell = simd::to_int(clamped);
        return clamped - simd::to_float(cell);
    }

    // Whether all 4^3 taps around `cell` lie inside the volume, so none needs clamping.
    bool interior(Vec3i cell) const {
        auto inside = [](int c, int size) { return c >= 1 && c + 2 < size; };
        return inside(cell.x, grid_.dims.x) && inside(cell.y, grid_.dims.y) &&
               inside(cell.z, grid_.dims.z);
    }
    const T* corner(Vec3i cell) const {
        return data_ + grid_.offset(cell.x - 1, cell.y - 1, cell.z - 1);
    }

    Taps clamped_taps(Vec3i cell) const {
        Taps t;
        for (int a = 0; a < 3; ++a) {
            std::ptrdiff_t stride =
                a == 0 ? 1 : (a == 1 ? grid_.stride_y : grid_.stride_z);
            std::ptrdiff_t* out = a == 0 ? t.x : (a == 1 ? t.y : t.z);
            for (int k = 0; k < 4; ++k) out[k] = stride * grid_.clamp(cell[a] - 1 + k, a);
        }
        return t;
    }

    float convolve(const Taps& t, const float wx[4], const float wy[4],
                   const float wz[4]) const {
        float sum = 0.f;
        for (int k = 0; k < 4; ++k) {
            float plane = 0.f;
            for (int j = 0; j < 4; ++j) {
                const T* row = data_ + t.z[k] + t.y[j];
                float line = wx[0] * float(row[t.x[0]]) + wx[1] * float(row[t.x[1]]) +
                             wx[2] * float(row[t.x[2]]) + wx[3] * float(row[t.x[3]]);
                plane += wy[j] * line;
            }
            sum += wz[k] * plane;
        }
        return sum;
    }

    // Away from the border the 16 rows of four voxels are contiguous: each row, loaded
    // as one vector, is weighted by its y and z weight and added to the column sums, and
    // the columns are weighted last.
    float convolve_interior(const T* corner, const float wx[4], const float wy[4],
                            const float wz[4]) const {
        simd::Float4 columns = {0.f, 0.f, 0.f, 0.f};
        for (int k = 0; k < 4; ++k)
            for (int j = 0; j < 4; ++j)
                columns += (wy[j] * wz[k]) *
                           simd::load4(corner + k * grid_.stride_z + j * grid_.stride_y);
        return wx[0] * columns[0] + wx[1] * columns[1] + wx[2] * columns[2] +
               wx[3] * columns[3];
    }

    const T* data_;
    Grid grid_;
    KeysKernel kernel_;
};

}  // namespace volvis
