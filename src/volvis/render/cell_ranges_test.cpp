#include "volvis/render/cell_ranges.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "volvis/render/cell_ranges_test_support.h"
#include "volvis/render/min_max_grid.h"
#include "volvis/sample/filters.h"

namespace volvis {
namespace {

using testing::bernstein_range;

// Random voxels of `type` in [0, 200) (shifted to [-90, 110) for Int16, quarters for
// Float32).
Volume random_volume(Vec3i dims, VoxelType type, unsigned seed) {
    std::mt19937 rng(seed);
    Volume v(dims, type);
    for (std::size_t i = 0; i < v.voxel_count(); ++i) {
        const int value = int(rng() % 200) - (type == VoxelType::Int16 ? 90 : 0);
        switch (type) {
            case VoxelType::UInt8:
                v.data<std::uint8_t>()[i] = std::uint8_t(value);
                break;
            case VoxelType::UInt16:
                v.data<std::uint16_t>()[i] = std::uint16_t(value * 300);
                break;
            case VoxelType::Int16:
                v.data<std::int16_t>()[i] = std::int16_t(value);
                break;
            case VoxelType::Float32:
                v.data<float>()[i] = float(value) * 0.25f;
                break;
        }
    }
    v.update_range();
    return v;
}

// [lo, hi] against the range of cell `cell`'s coefficients taken from their definition.
void expect_definition(const Volume& v, FilterTaps taps, float a, Vec3i cell, float lo,
                       float hi) {
    const ValueRange r = bernstein_range(v, taps, a, cell);
    const float tolerance =
        1e-5f * std::max(std::abs(v.range().min), std::abs(v.range().max));
    if (std::isinf(r.min)) {
        ASSERT_EQ(lo, r.min) << cell.x << "," << cell.y << "," << cell.z;
        ASSERT_EQ(hi, r.max) << cell.x << "," << cell.y << "," << cell.z;
    } else {
        ASSERT_NEAR(lo, r.min, tolerance) << cell.x << "," << cell.y << "," << cell.z;
        ASSERT_NEAR(hi, r.max, tolerance) << cell.x << "," << cell.y << "," << cell.z;
    }
}

// The planes of cells, asked for from `first` on, and blocks of cells from every cell
// whose coordinates are multiples of 3 (so some cross the volume's last cell), against
// the coefficients taken one cell at a time from their definition.
void expect_definition(const Volume& v, FilterTaps taps, float a, int first) {
    CellRanges ranges(v, taps, a);
    const Vec3i cells = ranges.cells();
    ASSERT_EQ(cells, CellRanges::cells(v.dims()));
    std::vector<float> lo(std::size_t(cells.x) * cells.y), hi(lo.size());
    for (int z = first; z < cells.z; ++z) {
        ranges.plane(z, lo.data(), hi.data());
        for (int y = 0; y < cells.y; ++y)
            for (int x = 0; x < cells.x; ++x) {
                const std::size_t i = std::size_t(x) + std::size_t(y) * cells.x;
                ASSERT_NO_FATAL_FAILURE(
                    expect_definition(v, taps, a, {x, y, z}, lo[i], hi[i]));
            }
    }
    constexpr int B = CellRanges::kBlock;
    float block_lo[B * B * B], block_hi[B * B * B];
    for (int z = first; z < cells.z; z += 3)
        for (int y = 0; y < cells.y; y += 3)
            for (int x = 0; x < cells.x; x += 3) {
                ranges.block({x, y, z}, block_lo, block_hi);
                for (int k = 0; k < B; ++k)
                    for (int j = 0; j < B; ++j)
                        for (int i = 0; i < B; ++i) {
                            const Vec3i cell{std::min(x + i, cells.x - 1),
                                             std::min(y + j, cells.y - 1),
                                             std::min(z + k, cells.z - 1)};
                            const int at = i + B * (j + B * k);
                            ASSERT_NO_FATAL_FAILURE(expect_definition(
                                v, taps, a, cell, block_lo[at], block_hi[at]))
                                << "block from " << x << "," << y << "," << z;
                        }
            }
}

// Every voxel type, axes of one and two voxels, a NaN, planes asked for from the first
// or from the middle on, and blocks.
TEST(CellRanges, AreTheRangesOfEachCellsBernsteinCoefficients) {
    unsigned seed = 1;
    for (Vec3i dims : {Vec3i{13, 9, 11}, Vec3i{7, 1, 6}, Vec3i{2, 5, 2}, Vec3i{1, 1, 4}})
        for (VoxelType type : {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16,
                               VoxelType::Float32}) {
            Volume v = random_volume(dims, type, seed++);
            if (type == VoxelType::Float32)
                v.data<float>()[v.index(dims.x - 1, 0, dims.z / 2)] = std::nanf("");
            for (FilterTaps taps : {FilterTaps::Corners, FilterTaps::Cubic})
                for (float a : {-0.75f, -0.5f})
                    for (int first : {0, CellRanges::cells(dims).z / 2}) {
                        SCOPED_TRACE(::testing::Message()
                                     << dims.x << "x" << dims.y << "x" << dims.z
                                     << " type " << int(type) << " taps " << int(taps)
                                     << " a " << a << " from " << first);
                        expect_definition(v, taps, a, first);
                    }
        }
}

// What matters: no filter reconstructs a value outside its cell's range (but for
// rounding), anywhere in the cell, for any Keys parameter, the volume's faces included.
TEST(CellRanges, BoundEveryValueTheFiltersReconstructInTheCell) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.f, 1.f);
    for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::Float32}) {
        const Volume v = random_volume({11, 10, 9}, type, 17);
        const Vec3i d = v.dims();
        const float margin = rounding_margin(v.range());
        visit_voxel_type(type, [&](auto tag) {
            using T = decltype(tag);
            const T* voxels = v.data<T>();
            const Grid grid(d);
            for (float a : {-1.f, -0.75f, -0.5f, 0.f}) {
                const CubicFilter<T> cubic(voxels, d, a);
                const LinearFilter<T> linear(voxels, d);
                const NearestFilter<T> nearest(voxels, d);
                for (FilterTaps taps : {FilterTaps::Corners, FilterTaps::Cubic}) {
                    CellRanges ranges(v, taps, a);
                    const Vec3i cells = ranges.cells();
                    std::vector<std::vector<float>> lo(std::size_t(cells.z)),
                        hi(std::size_t(cells.z));
                    for (int z = 0; z < cells.z; ++z) {
                        lo[std::size_t(z)].resize(std::size_t(cells.x) * cells.y);
                        hi[std::size_t(z)].resize(lo[std::size_t(z)].size());
                        ranges.plane(z, lo[std::size_t(z)].data(),
                                     hi[std::size_t(z)].data());
                    }
                    for (int i = 0; i < 20000; ++i) {
                        Vec3f p;  // anywhere, an eighth of the time on a face
                        for (int axis = 0; axis < 3; ++axis) {
                            const float extent = float(d[axis] - 1);
                            const unsigned where = rng() % 16;
                            p[axis] = where == 0
                                          ? 0.f
                                          : (where == 1 ? extent : extent * unit(rng));
                        }
                        Vec3i c;
                        for (int axis = 0; axis < 3; ++axis)
                            c[axis] = grid.linear_cell(grid.clamped(p[axis], axis), axis);
                        const std::size_t at =
                            std::size_t(c.x) + std::size_t(c.y) * cells.x;
                        const ValueRange r = widened(
                            {lo[std::size_t(c.z)][at], hi[std::size_t(c.z)][at]}, margin);
                        const float values[2] = {
                            taps == FilterTaps::Cubic ? cubic(p) : linear(p), nearest(p)};
                        for (int f = 0; f < (taps == FilterTaps::Cubic ? 1 : 2); ++f) {
                            ASSERT_GE(values[f], r.min)
                                << a << " " << p.x << "," << p.y << "," << p.z;
                            ASSERT_LE(values[f], r.max)
                                << a << " " << p.x << "," << p.y << "," << p.z;
                        }
                    }
                }
            }
        });
    }
}

// No valid range of a cell is narrower than its corners, which the filters reconstruct
// exactly; in a linear field that is all a cell's tri-cubic range is, for any Keys
// parameter in [-1, 0] (cells away from the faces, where clamped taps bend the field).
TEST(CellRanges, AreThoseOfTheCornersInALinearField) {
    const Vec3i d{10, 9, 8};
    Volume v(d, VoxelType::Float32);
    for (int z = 0; z < d.z; ++z)
        for (int y = 0; y < d.y; ++y)
            for (int x = 0; x < d.x; ++x)
                v.data<float>()[v.index(x, y, z)] = 3.f * x + 2.f * y - 1.5f * z + 100.f;
    v.update_range();
    for (float a : {-1.f, -0.75f, -0.5f, 0.f}) {
        CellRanges ranges(v, FilterTaps::Cubic, a);
        const Vec3i cells = ranges.cells();
        std::vector<float> lo(std::size_t(cells.x) * cells.y), hi(lo.size());
        for (int z = 0; z < cells.z; ++z) {
            ranges.plane(z, lo.data(), hi.data());
            if (z < 1 || z + 2 >= d.z) continue;
            for (int y = 1; y + 2 < d.y; ++y)
                for (int x = 1; x + 2 < d.x; ++x) {
                    const std::size_t i = std::size_t(x) + std::size_t(y) * cells.x;
                    const float corner = v.value(x, y, z);
                    EXPECT_NEAR(lo[i], corner - 1.5f, 1e-4f) << a;
                    EXPECT_NEAR(hi[i], corner + 5.f, 1e-4f) << a;
                }
        }
    }
}

// Where the data steps, the Keys cubic overshoots; the range bounds the overshoot, by
// less than three times what dense sampling finds and by far less than the most that
// any taps can give (0.8 times their range for a = -0.75).
TEST(CellRanges, BoundTheOvershootAtAStep) {
    const Vec3i d{16, 6, 6};
    Volume v(d, VoxelType::UInt8);
    for (int z = 0; z < d.z; ++z)
        for (int y = 0; y < d.y; ++y)
            for (int x = 8; x < d.x; ++x) v.data<std::uint8_t>()[v.index(x, y, z)] = 100;
    v.update_range();
    const CubicFilter<std::uint8_t> cubic(v.data<std::uint8_t>(), d, -0.75f);
    CellRanges ranges(v, FilterTaps::Cubic, -0.75f);
    const Vec3i cells = ranges.cells();
    std::vector<float> lo(std::size_t(cells.x) * cells.y), hi(lo.size());
    ranges.plane(2, lo.data(), hi.data());
    float bound_hi = -1e9f, bound_lo = 1e9f, found_hi = -1e9f, found_lo = 1e9f;
    for (int x = 5; x < 11; ++x) {
        bound_lo = std::min(bound_lo, lo[std::size_t(x + 2 * cells.x)]);
        bound_hi = std::max(bound_hi, hi[std::size_t(x + 2 * cells.x)]);
        for (int i = 0; i <= 1000; ++i) {
            const float value = cubic(Vec3f(float(x) + float(i) / 1000.f, 2.5f, 2.5f));
            found_lo = std::min(found_lo, value), found_hi = std::max(found_hi, value);
        }
    }
    EXPECT_GT(found_hi, 105.f);  // the Keys cubic does overshoot: by about 11
    EXPECT_LT(found_lo, -5.f);
    EXPECT_GE(bound_hi, found_hi);
    EXPECT_LE(bound_lo, found_lo);
    EXPECT_LT(bound_hi - 100.f, 3.f * (found_hi - 100.f));
    EXPECT_GT(bound_lo, 3.f * found_lo);
}

}  // namespace
}  // namespace volvis
