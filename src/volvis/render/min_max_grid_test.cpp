#include "volvis/render/min_max_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "volvis/render/cell_ranges_test_support.h"
#include "volvis/render/renderer.h"
#include "volvis/sample/filters.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis {
namespace {

TEST(MinMaxGrid, BricksCoverTheirCellsAndOneCellMore) {
    Volume v({20, 17, 9}, VoxelType::UInt8);
    v.data<std::uint8_t>()[v.index(10, 3, 4)] = 200;
    v.update_range();
    MinMaxGrid corners(v, FilterTaps::Corners, 8), cubic(v, FilterTaps::Cubic, 8);
    const float m = corners.margin();
    EXPECT_EQ(m, cubic.margin());
    EXPECT_GT(m, 0.f);
    EXPECT_LT(m, 0.1f);
    // 19, 16 and 8 cells: 3, 2 and 1 bricks of 8.
    EXPECT_EQ(corners.bricks(), Vec3i(3, 2, 1));
    EXPECT_EQ(cubic.bricks(), Vec3i(3, 2, 1));
    // Voxel x = 10 lies in brick 1 (cells 8..15). Brick 0 covers the cells 0..8, whose
    // corners end at voxel 9: tri-cubically cell 8 reads voxel 10 with a negative weight,
    // so brick 0 reaches below 0, and only as high as two negative lobes take it. Brick 2
    // (cells 15..18) is as dark.
    EXPECT_EQ(corners.range(corners.index(0, 0, 0)).max, m);
    const ValueRange lobe = cubic.range(cubic.index(0, 0, 0));
    EXPECT_LT(lobe.min, -10.f);
    EXPECT_GT(lobe.max, m);
    EXPECT_LT(lobe.max, 20.f);
    for (const MinMaxGrid* grid : {&corners, &cubic}) {
        EXPECT_EQ(grid->range(grid->index(1, 0, 0)).max, 200.f + m);
        EXPECT_EQ(grid->range(grid->index(2, 0, 0)).max, m);
        EXPECT_EQ(grid->range(grid->index(1, 1, 0)).max, m);
    }
    EXPECT_EQ(corners.range(corners.index(1, 0, 0)).min, -m);
    // Bricks of 4: 5, 4 and 2 of them. x = 10 is in brick 2 (cells 8..11); brick 1
    // covers the cells 3..8 and brick 3 11..16, which read it tri-cubically only.
    MinMaxGrid fine(v, FilterTaps::Corners, 4), fine_cubic(v, FilterTaps::Cubic, 4);
    EXPECT_EQ(fine.bricks(), Vec3i(5, 4, 2));
    for (int bx = 0; bx < 5; ++bx) {
        const ValueRange r = fine.range(fine.index(bx, 0, 1)),
                         c = fine_cubic.range(fine.index(bx, 0, 1));
        EXPECT_EQ(r.max, bx == 2 ? 200.f + m : m) << bx;
        EXPECT_EQ(c.max > 100.f, bx == 2) << bx;
        EXPECT_EQ(c.min < -10.f, bx >= 1 && bx <= 3) << bx;
        if (bx == 0 || bx == 4) {
            EXPECT_EQ(c.max, m) << bx;
        }
    }
}

// Each brick's range is that of its cells and one cell more on every side (clamped into
// the volume), found by a search, widened by the margin: tri-linearly the range of the
// voxels they span, tri-cubically that of their Bernstein coefficients; [-inf, inf]
// where one of the taps is NaN.
TEST(MinMaxGrid, BrickRangesAreThoseOfTheCellsTheyCover) {
    std::mt19937 rng(5);
    for (Vec3i dims : {Vec3i{23, 18, 27}, Vec3i{9, 1, 14}, Vec3i{2, 2, 2}})
        for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::Float32}) {
            Volume v(dims, type);
            for (int z = 0; z < dims.z; ++z)
                for (int y = 0; y < dims.y; ++y)
                    for (int x = 0; x < dims.x; ++x) {
                        const int value =
                            int(rng() % 200) - (type == VoxelType::Int16 ? 90 : 0);
                        const std::size_t i = v.index(x, y, z);
                        if (type == VoxelType::UInt8)
                            v.data<std::uint8_t>()[i] = std::uint8_t(value);
                        if (type == VoxelType::Int16)
                            v.data<std::int16_t>()[i] = std::int16_t(value);
                        if (type == VoxelType::Float32)
                            v.data<float>()[i] = float(value) * 0.25f;
                    }
            if (type == VoxelType::Float32)
                v.data<float>()[v.index(dims.x - 1, 0, dims.z / 2)] = std::nanf("");
            v.update_range();
            const Vec3i cells = CellRanges::cells(dims);
            for (FilterTaps taps : {FilterTaps::Corners, FilterTaps::Cubic}) {
                // Per cell: its corners' range, the voxels one further, or its Bernstein
                // coefficients'.
                std::vector<ValueRange> cell_range;
                for (int z = 0; z < cells.z; ++z)
                    for (int y = 0; y < cells.y; ++y)
                        for (int x = 0; x < cells.x; ++x) {
                            if (taps == FilterTaps::Cubic) {
                                cell_range.push_back(
                                    testing::bernstein_range(v, taps, -0.75f, {x, y, z}));
                                continue;
                            }
                            ValueRange c{INFINITY, -INFINITY};
                            bool nan = false;
                            for (int k = 0; k < 2; ++k)
                                for (int j = 0; j < 2; ++j)
                                    for (int i = 0; i < 2; ++i) {
                                        const float value =
                                            v.value(std::min(x + i, dims.x - 1),
                                                    std::min(y + j, dims.y - 1),
                                                    std::min(z + k, dims.z - 1));
                                        nan |= std::isnan(value);
                                        c = {std::min(c.min, value),
                                             std::max(c.max, value)};
                                    }
                            cell_range.push_back(nan ? ValueRange{-INFINITY, INFINITY}
                                                     : c);
                        }
                for (int size : {MinMaxGrid::kFineBrick, MinMaxGrid::kCoarseBrick}) {
                    const MinMaxGrid grid(v, taps, size, -0.75f);
                    auto span = [&](int b, int n, int& lo, int& hi) {
                        lo = std::max(b * size - 1, 0);
                        hi = std::min((b + 1) * size, n - 1);
                    };
                    const Vec3i bricks = grid.bricks();
                    for (int bz = 0; bz < bricks.z; ++bz)
                        for (int by = 0; by < bricks.y; ++by)
                            for (int bx = 0; bx < bricks.x; ++bx) {
                                int x0, x1, y0, y1, z0, z1;
                                span(bx, cells.x, x0, x1), span(by, cells.y, y0, y1),
                                    span(bz, cells.z, z0, z1);
                                float lo = INFINITY, hi = -INFINITY;
                                for (int z = z0; z <= z1; ++z)
                                    for (int y = y0; y <= y1; ++y)
                                        for (int x = x0; x <= x1; ++x) {
                                            const ValueRange c = cell_range[std::size_t(
                                                x + cells.x * (y + cells.y * z))];
                                            lo = std::min(lo, c.min),
                                            hi = std::max(hi, c.max);
                                        }
                                const ValueRange expected =
                                    widened({lo, hi}, grid.margin());
                                const ValueRange r = grid.range(grid.index(bx, by, bz));
                                if (std::isinf(lo)) {
                                    ASSERT_EQ(r.min, lo)
                                        << bx << ", " << by << ", " << bz;
                                    ASSERT_EQ(r.max, hi)
                                        << bx << ", " << by << ", " << bz;
                                    continue;
                                }
                                ASSERT_NEAR(r.min, expected.min, 1e-3f)
                                    << bx << ", " << by << ", " << bz;
                                ASSERT_NEAR(r.max, expected.max, 1e-3f)
                                    << bx << ", " << by << ", " << bz;
                            }
                }
            }
        }
}

// Every value a filter reconstructs in a brick, also a hair outside it, lies in the
// brick's range. One bright voxel in the dark, moved across the faces of the bricks
// around it on each axis.
TEST(MinMaxGrid, ABricksRangeBoundsItsFilterAnywhereInIt) {
    const Vec3i dims{29, 29, 29};  // 28 cells: 4 bricks of 8, 7 of 4 on each axis
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(0.f, 1.f);
    constexpr float kHair = 1e-3f;
    for (int size : {MinMaxGrid::kFineBrick, MinMaxGrid::kCoarseBrick})
        for (int axis = 0; axis < 3; ++axis)
            for (int at = 5; at <= 19; ++at) {
                Volume v(dims, VoxelType::UInt8);
                Vec3i bright{12, 12, 12};
                bright[axis] = at;
                v.data<std::uint8_t>()[v.index(bright.x, bright.y, bright.z)] = 200;
                v.update_range();
                const MinMaxGrid corners(v, FilterTaps::Corners, size),
                    cubic(v, FilterTaps::Cubic, size);
                const std::uint8_t* voxels = v.data<std::uint8_t>();
                const NearestFilter<std::uint8_t> nearest(voxels, dims);
                const LinearFilter<std::uint8_t> linear(voxels, dims);
                const CubicFilter<std::uint8_t> keys(voxels, dims, -0.75f);
                for (int i = 0; i < 4000; ++i) {
                    const unsigned n = unsigned(corners.bricks().x);
                    Vec3i b{int(rng() % n), int(rng() % n), int(rng() % n)};
                    Vec3f
                        p;  // on each axis a hair outside a face of b, or anywhere between
                    for (int a = 0; a < 3; ++a) {
                        float lo = float(b[a] * size) - kHair,
                              hi = float((b[a] + 1) * size) + kHair;
                        unsigned where = rng() % 4;
                        p[a] = where == 0
                                   ? lo
                                   : (where == 1 ? hi : lo + (hi - lo) * unit(rng));
                        p[a] = std::clamp(p[a], 0.f, float(dims[a] - 1));
                    }
                    const int brick = corners.index(b.x, b.y, b.z);
                    const ValueRange r = corners.range(brick), c = cubic.range(brick);
                    for (float value : {nearest(p), linear(p)}) {
                        ASSERT_GE(value, r.min) << axis << " " << at << " " << p.x << ","
                                                << p.y << "," << p.z;
                        ASSERT_LE(value, r.max) << axis << " " << at << " " << p.x << ","
                                                << p.y << "," << p.z;
                    }
                    const float value = keys(p);
                    ASSERT_GE(value, c.min)
                        << axis << " " << at << " " << p.x << "," << p.y << "," << p.z;
                    ASSERT_LE(value, c.max)
                        << axis << " " << at << " " << p.x << "," << p.y << "," << p.z;
                }
            }
}

// Each cell's code is what its range (its corners, or its Bernstein coefficients, found
// by a search; cells beyond the volume's last take the last's) widened by the grid's
// margin makes of it: for compositing one bit, whether it shows anything, for
// isosurfaces two, whether it spans the iso value or else lies below it; bricks that are
// not candidates have every code 0, and a brick with a NaN has every bit set.
TEST(CellCodes, AreWhatTheCellsRangesSay) {
    const Vec3i dims{19, 14, 11};  // 18, 13 and 10 cells: 5, 4 and 3 bricks of 4
    Volume v(dims, VoxelType::UInt8);
    std::mt19937 rng(5);
    for (int i = 0; i < dims.x * dims.y * dims.z; ++i)
        v.data<std::uint8_t>()[i] = rng() % 8 == 0 ? std::uint8_t(100 + rng() % 100) : 0;
    v.update_range();
    // Shows a range that reaches above 150; iso value 150.
    auto shows = [](ValueRange r) { return r.max > 150.f; };
    auto iso_side = [](ValueRange r) {
        return r.max < 150.f ? 2u : (r.min > 150.f ? 0u : 1u);
    };
    for (FilterTaps taps : {FilterTaps::Corners, FilterTaps::Cubic}) {
        const MinMaxGrid grid(v, taps, MinMaxGrid::kFineBrick, -0.75f);
        const Vec3i bricks = grid.bricks();
        std::vector<std::uint8_t> candidate(std::size_t(grid.brick_count()));
        for (std::uint8_t& c : candidate) c = rng() % 4 != 0;
        const LargeArray<std::uint32_t> words = visible_cells(v, grid, candidate, shows);
        const LargeArray<std::uint32_t> sides =
            cell_codes<2>(v, grid, candidate, iso_side);
        ASSERT_EQ(words.size(), 2 * std::size_t(grid.brick_count()));
        ASSERT_EQ(sides.size(), 4 * std::size_t(grid.brick_count()));
        const Vec3i cells = CellRanges::cells(dims);
        int shown = 0, sided[4] = {};
        for (int z = 0; z < 4 * bricks.z; ++z)
            for (int y = 0; y < 4 * bricks.y; ++y)
                for (int x = 0; x < 4 * bricks.x; ++x) {
                    const ValueRange range =
                        widened(testing::bernstein_range(
                                    v, taps, -0.75f,
                                    {std::min(x, cells.x - 1), std::min(y, cells.y - 1),
                                     std::min(z, cells.z - 1)}),
                                grid.margin());
                    const int brick = grid.index(x / 4, y / 4, z / 4);
                    const int bit = x % 4 + 4 * (y % 4) + 16 * (z % 4);
                    const bool set =
                        (words[2 * std::size_t(brick) + bit / 32] >> (bit % 32)) & 1;
                    const bool expected = candidate[std::size_t(brick)] && shows(range);
                    ASSERT_EQ(set, expected) << x << "," << y << "," << z;
                    shown += set;
                    const unsigned side =
                        (sides[4 * std::size_t(brick) + 2 * bit / 32] >> (2 * bit % 32)) &
                        3;
                    ASSERT_EQ(side, candidate[std::size_t(brick)] ? iso_side(range) : 0u)
                        << x << "," << y << "," << z;
                    ++sided[side];
                }
        EXPECT_GT(shown, 100);  // the volume has enough bright voxels to tell
        EXPECT_GT(sided[1], 100);
        EXPECT_GT(sided[2], 100);
    }
    Volume f(dims, VoxelType::Float32);
    f.data<float>()[f.index(9, 9, 9)] = std::nanf("");
    f.update_range();
    const MinMaxGrid grid(f, FilterTaps::Corners, MinMaxGrid::kFineBrick);
    const std::vector<std::uint8_t> all(std::size_t(grid.brick_count()), 1);
    const LargeArray<std::uint32_t> words =
        visible_cells(f, grid, all, [](ValueRange) { return false; });
    const LargeArray<std::uint32_t> sides =
        cell_codes<2>(f, grid, all, [](ValueRange) { return 0u; });
    const int brick = grid.index(2, 2, 2);
    EXPECT_EQ(words[2 * std::size_t(brick)], ~0u);
    EXPECT_EQ(words[2 * std::size_t(brick) + 1], ~0u);
    EXPECT_EQ(words[0], 0u);
    for (int w = 0; w < 4; ++w) EXPECT_EQ(sides[4 * std::size_t(brick) + w], ~0u);
    EXPECT_EQ(sides[0], 0u);
}

// Dilated cell masks against a search of each cell's neighbourhood: a few scattered
// cells, in the corners and on the faces of bricks, grow into the boxes about them,
// across the bricks' faces, edges and corners and clipped at the grid's faces.
TEST(CellCodes, DilatedMasksAreTheBoxesAboutTheSetCells) {
    const Vec3i bricks{4, 3, 5}, cells = bricks * 4;
    auto bit_of = [&](const LargeArray<std::uint32_t>& words, Vec3i c) {
        const std::size_t brick =
            std::size_t(c.x / 4 + bricks.x * (c.y / 4 + bricks.y * (c.z / 4)));
        const int bit = c.x % 4 + 4 * (c.y % 4) + 16 * (c.z % 4);
        return bool((words[2 * brick + std::size_t(bit / 32)] >> (bit % 32)) & 1);
    };
    const std::vector<Vec3i> set = {{3, 3, 3}, {4, 8, 0}, {15, 11, 19}, {9, 6, 13}};
    LargeArray<std::uint32_t> words(2 * std::size_t(bricks.x * bricks.y * bricks.z), 0);
    for (Vec3i c : set) {
        const std::size_t brick =
            std::size_t(c.x / 4 + bricks.x * (c.y / 4 + bricks.y * (c.z / 4)));
        const int bit = c.x % 4 + 4 * (c.y % 4) + 16 * (c.z % 4);
        words[2 * brick + std::size_t(bit / 32)] |= 1u << (bit % 32);
    }
    for (int radius : {0, 1, 2, 5}) {
        const LargeArray<std::uint32_t> dilated = dilated_cells(words, bricks, radius);
        ASSERT_EQ(dilated.size(), words.size());
        int count = 0;
        for (int z = 0; z < cells.z; ++z)
            for (int y = 0; y < cells.y; ++y)
                for (int x = 0; x < cells.x; ++x) {
                    bool near = false;
                    for (Vec3i c : set)
                        near |= std::max({std::abs(c.x - x), std::abs(c.y - y),
                                          std::abs(c.z - z)}) <= radius;
                    ASSERT_EQ(bit_of(dilated, {x, y, z}), near)
                        << x << "," << y << "," << z << " radius " << radius;
                    count += near;
                }
        EXPECT_GE(count, radius == 0 ? 4 : 27);
    }
}

// The capped Chebyshev distance from cell (x, y, z) to the nearest stop, by search.
int nearest_stop(Vec3i dims, const std::vector<std::uint8_t>& stop, int x, int y, int z) {
    const int reach = kFarthestBrick - 1;
    int nearest = kFarthestBrick;
    for (int w = std::max(z - reach, 0); w <= std::min(z + reach, dims.z - 1); ++w)
        for (int v = std::max(y - reach, 0); v <= std::min(y + reach, dims.y - 1); ++v)
            for (int u = std::max(x - reach, 0); u <= std::min(x + reach, dims.x - 1);
                 ++u)
                if (stop[std::size_t(u + dims.x * (v + dims.y * w))])
                    nearest = std::min(
                        nearest,
                        std::max({std::abs(u - x), std::abs(v - y), std::abs(w - z)}));
    return nearest;
}

TEST(BrickDistances, AreTheCappedChebyshevDistancesToTheNearestStop) {
    for (Vec3i dims : {Vec3i{13, 7, 21}, Vec3i{40, 3, 5}, Vec3i{1, 1, 30}}) {
        std::mt19937 rng(7);
        std::vector<std::uint8_t> stop(std::size_t(dims.x) * dims.y * dims.z);
        for (std::size_t i = 0; i < stop.size(); ++i) stop[i] = rng() % 97 == 0;
        LargeArray<std::uint8_t> d = brick_distances(dims, stop);
        for (int z = 0; z < dims.z; ++z)
            for (int y = 0; y < dims.y; ++y)
                for (int x = 0; x < dims.x; ++x)
                    EXPECT_EQ(d[std::size_t(x + dims.x * (y + dims.y * z))],
                              nearest_stop(dims, stop, x, y, z))
                        << x << ", " << y << ", " << z;
    }
    LargeArray<std::uint8_t> none =
        brick_distances({4, 4, 4}, std::vector<std::uint8_t>(64));
    EXPECT_EQ(none, LargeArray<std::uint8_t>(64, kFarthestBrick));
}

// Planes shared out among threads and planes wider than a block of columns: the
// distances across the seams are those of one pass.
TEST(BrickDistances, AreTheSameAcrossThePartsTheyAreComputedIn) {
    const Vec3i dims{70, 45, 38};
    std::mt19937 rng(11);
    std::vector<std::uint8_t> stop(std::size_t(dims.x) * dims.y * dims.z);
    for (std::size_t i = 0; i < stop.size(); ++i) stop[i] = rng() % 3000 == 0;
    LargeArray<std::uint8_t> d = brick_distances(dims, stop);
    ASSERT_EQ(d.size(), stop.size());
    for (int n = 0; n < 4000; ++n) {
        const int x = int(rng() % 70), y = int(rng() % 45), z = int(rng() % 38);
        ASSERT_EQ(d[std::size_t(x + dims.x * (y + dims.y * z))],
                  nearest_stop(dims, stop, x, y, z))
            << x << ", " << y << ", " << z;
    }
}

TEST(MinMaxGrid, ABrickWithANanIsUnbounded) {
    Volume v({9, 9, 9}, VoxelType::Float32);
    v.data<float>()[v.index(4, 4, 4)] = std::nanf("");
    MinMaxGrid grid(v, FilterTaps::Corners, MinMaxGrid::kCoarseBrick);
    EXPECT_EQ(grid.range(0).min, -std::numeric_limits<float>::infinity());
    EXPECT_EQ(grid.range(0).max, std::numeric_limits<float>::infinity());
}

// A volume keeps the brick classification of its last frame for the next; frames that
// classify differently (another transfer function, iso value, filter, Keys parameter or
// mode) must get the image a fresh volume gives them. Two blocks, of 100 and of 200, in
// bricks of their own: a classification made for the one would hide the other. An iso
// value of 215 only the Keys cubic's overshoot at the edges of the block of 200 reaches,
// which it does not with a = 0.
TEST(BrickClassification, AKeptOneIsOnlyReusedForTheSameClassification) {
    Volume volume({48, 48, 48}, VoxelType::UInt8);
    for (int z = 0; z < 48; ++z)
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 48; ++x) {
                auto inside = [&](int lo, int hi) {
                    return x >= lo && x < hi && y >= lo && y < hi && z >= lo && z < hi;
                };
                volume.data<std::uint8_t>()[volume.index(x, y, z)] =
                    inside(4, 14) ? 100 : (inside(30, 42) ? 200 : 0);
            }
    volume.update_range();
    auto showing = [](float value) {
        return TransferFunction1D({{value - 30.f, {1, 1, 1, 0}},
                                   {value, {1, 0.5f, 0.2f, 0.5f}},
                                   {value + 30.f, {1, 1, 1, 0}}});
    };
    FrameCache kept(std::make_shared<const Volume>(volume));
    std::vector<Scene> scenes(8);
    for (Scene& scene : scenes) scene.image.width = scene.image.height = 40;
    scenes[0].transfer_function = showing(200.f);
    scenes[1].transfer_function = showing(100.f);
    scenes[2] = scenes[1];
    scenes[2].view.azimuth = 70.f;  // the same classification, another view
    scenes[3] = scenes[2];
    scenes[3].sampling.interpolation = Interpolation::Cubic;
    scenes[3].sampling.cubic_a = 0.f;
    scenes[4].mode = scenes[5].mode = RenderMode::Isosurface;
    scenes[4].iso.value = 150.f, scenes[5].iso.value = 50.f;
    scenes[6] = scenes[4];
    scenes[6].iso.value = 215.f;
    scenes[6].sampling.interpolation = Interpolation::Cubic;
    scenes[6].sampling.cubic_a = 0.f;
    scenes[7] = scenes[6];
    scenes[7].sampling.cubic_a = -0.75f;
    // Pre-integrated at a step of 3 voxels, the cell codes are dilated (segments through
    // the faces of the box of 200 cross the value 100 between clear cells); a
    // classification whose codes are not is not reused.
    scenes.push_back(scenes[1]);
    scenes.push_back(scenes[2]);
    scenes.push_back(scenes[2]);
    scenes.back().sampling.step = 3.f;
    std::vector<Image> images;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        FrameCache fresh(std::make_shared<const Volume>(volume));
        images.push_back(kept.render(scenes[i]));
        ASSERT_EQ(images.back().pixels(), fresh.render(scenes[i]).pixels())
            << "scene " << i;
    }
    EXPECT_NE(images[6].pixels(), images[7].pixels());
}

// A volume with matter out to its faces, among clear air: the rays of a packet enter it
// at different depths, and some of them in matter.
Volume matter_at_the_faces() {
    Volume v({40, 36, 44}, VoxelType::UInt8);
    for (int z = 0; z < 44; ++z)
        for (int y = 0; y < 36; ++y)
            for (int x = 0; x < 40; ++x) {
                const double wave =
                    std::sin(x / 3.0) * std::sin(y / 4.0) * std::sin(z / 5.0);
                const bool air = (x / 6 + y / 5 + z / 7) % 3 == 0;
                v.data<std::uint8_t>()[v.index(x, y, z)] =
                    air ? 0 : std::uint8_t(130.0 + 120.0 * wave);
            }
    v.update_range();
    return v;
}

void expect_skipping_equals_marching(FrameCache& data, const char* mode,
                                     Interpolation interpolation) {
    Scene scene;
    scene.mode = parse_render_mode(std::string(mode) == "phong" ? "composite" : mode);
    scene.shading.model =
        std::string(mode) == "composite" ? ShadingModel::None : ShadingModel::Phong;
    scene.sampling.interpolation = interpolation;
    scene.image.width = scene.image.height = 48;
    scene.view.azimuth = 37.f, scene.view.elevation = 21.f;
    scene.transfer_function = ct_transfer_function(50.f, 150.f, 255.f);
    scene.iso.value = 150.f;
    for (bool jitter : {false, true}) {
        scene.sampling.jitter = jitter;
        for (std::optional<IndexBox> brick :
             {std::optional<IndexBox>{},
              std::optional<IndexBox>{{{5, 9, 2}, {40, 63, 50}}}}) {
            RenderOptions on, off;
            on.depth = off.depth = true;
            on.brick = off.brick = brick;
            off.empty_space_skipping = false;
            RenderStats skipped, marched;
            Image a = data.render(scene, on, &skipped),
                  b = data.render(scene, off, &marched);
            ASSERT_EQ(a.pixels(), b.pixels()) << mode << " jitter " << jitter;
            for (int y = 0; y < a.height(); ++y)
                for (int x = 0; x < a.width(); ++x)
                    ASSERT_EQ(a.depth(x, y), b.depth(x, y)) << x << "," << y;
            EXPECT_LE(skipped.samples, marched.samples);
        }
    }
}

// Empty-space skipping must not change a single pixel, in any mode, with any filter.
class SkippingEqualsMarching
    : public ::testing::TestWithParam<std::tuple<const char*, Interpolation>> {};

TEST_P(SkippingEqualsMarching, PixelForPixel) {
    static FrameCache head(std::make_shared<const Volume>(make_ct_like(64))),
        faces(std::make_shared<const Volume>(matter_at_the_faces()));
    for (FrameCache* volume : {&head, &faces}) {
        SCOPED_TRACE(volume == &head ? "CT-like head" : "matter at the faces");
        expect_skipping_equals_marching(*volume, std::get<0>(GetParam()),
                                        std::get<1>(GetParam()));
    }
}

INSTANTIATE_TEST_SUITE_P(
    Modes, SkippingEqualsMarching,
    ::testing::Combine(::testing::Values("mip", "composite", "phong", "iso", "tf2d"),
                       ::testing::Values(Interpolation::Nearest, Interpolation::Linear,
                                         Interpolation::Cubic)),
    [](const auto& info) {
        return std::string(std::get<0>(info.param)) + "_" +
               std::string(to_string(std::get<1>(info.param)));
    });

// The rays of a packet that crosses an edge of the volume enter it at different depths,
// the later ones further from the edge. Where only those meet matter at once (a layer
// along one face that stops short of the edge), a packet steps over the air of the
// first ones but not over the matter the later ones start in.
TEST(Render, SkippingKeepsTheMatterThatLaterRaysStartIn) {
    Volume v({32, 32, 32}, VoxelType::UInt8);
    for (int z = 0; z < 3; ++z)
        for (int y = 0; y < 32; ++y)
            for (int x = 5; x < 32; ++x) v.data<std::uint8_t>()[v.index(x, y, z)] = 200;
    v.update_range();
    FrameCache data(std::make_shared<const Volume>(std::move(v)));
    for (const char* mode : {"composite", "iso", "mip"})
        for (float azimuth : {0.f, 90.f, 180.f, 270.f})
            for (float elevation : {-35.f, 35.f}) {
                Scene scene;
                scene.mode = parse_render_mode(mode);
                scene.image.width = scene.image.height = 64;
                scene.view.azimuth = azimuth, scene.view.elevation = elevation;
                scene.transfer_function = ct_transfer_function(50.f, 150.f, 255.f);
                scene.iso.value = 100.f;
                RenderOptions off;
                off.empty_space_skipping = false;
                ASSERT_EQ(data.render(scene).pixels(), data.render(scene, off).pixels())
                    << mode << " azimuth " << azimuth << " elevation " << elevation;
            }
}

TEST(Render, EmptySpaceSkippingSkipsTheAir) {
    // The CT-like head fills a small part of its box: most samples lie in clear air.
    // Samples count where a packet evaluates them, also in lanes whose brick is clear:
    // more pixels than voxels across, as in real frames, keep packets small against
    // the bricks.
    static FrameCache data(std::make_shared<const Volume>(make_ct_like(64)));
    Scene scene;
    scene.mode = RenderMode::Composite;
    scene.image.width = scene.image.height = 128;
    scene.transfer_function = TransferFunction1D(
        {{0.f, {0, 0, 0, 0}}, {50.f, {1, 1, 1, 0.f}}, {255.f, {1, 1, 1, 0.5f}}});
    RenderOptions off;
    off.empty_space_skipping = false;
    RenderStats skipped, marched;
    data.render(scene, {}, &skipped);
    data.render(scene, off, &marched);
    EXPECT_LT(skipped.samples, marched.samples * 3 / 4);
}

}  // namespace
}  // namespace volvis
