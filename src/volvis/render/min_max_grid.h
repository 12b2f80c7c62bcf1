// MinMaxGrid: the range of voxel values each brick of B^3 cells can reconstruct to,
// derived once per volume, so that a frame can tell which bricks its transfer function, iso
// value or running maximum makes empty and step over them (empty-space skipping).
//
// Brick b covers the cells [b B, (b + 1) B) on each axis. Its range is taken over
// the voxels those cells' filter taps read (the cells' corners, and for tri-cubic
// reconstruction one voxel more on every side) plus one voxel on every side for sample
// positions that rounding puts a hair outside the brick. So it bounds the filter anywhere
// in the brick; tri-cubic reconstruction can overshoot its taps, by as much as
// cubic_overshoot() says. cell_codes() looks inside the bricks that a frame cannot step
// over, at the cells one by one.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "volvis/render/lookup_tables.h"
#include "volvis/util/large_arrays.h"
#include "volvis/util/thread_pool.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

// How far the Keys cubic with parameter a can reconstruct beyond its taps, as a fraction
// of their range: a value lies within [min - e (max - min), max + e (max - min)].
float cubic_overshoot(float a);

// A brick's range widened for reconstruction overshoot (as a fraction of its width) and
// for float rounding in the filters.
inline ValueRange widened(ValueRange r, float overshoot) {
    if (!std::isfinite(r.max - r.min)) return r;
    float margin = overshoot * (r.max - r.min) +
                   1e-5f * std::max(std::abs(r.min), std::abs(r.max)) + 1e-30f;
    return {r.min - margin, r.max + margin};
}

// Per cell of a grid of `dims` cells (x fastest), the Chebyshev distance in cells to the
// nearest cell where `stop` is not 0, capped at kFarthestBrick: a packet of rays at distance
// D crosses no stop cell before it leaves the cube of cells within D - 1 of its own.
constexpr int kFarthestBrick = 16;
LargeArray<std::uint8_t> brick_distances(Vec3i dims, std::span<const std::uint8_t> stop);

// The voxels a filter reads for a sample: the corners of its cell (nearest, tri-linear) or
// those and one voxel more on every side (tri-cubic).
enum class FilterTaps { Corners, Cubic };

// Whether any of the table entries `e` is visible, where `visible_before[i]` counts the
// visible entries before entry i (one element more than the table).
inline bool any_visible(EntrySpan e, const std::vector<int>& visible_before) {
    return visible_before[std::size_t(e.last) + 1] > visible_before[std::size_t(e.first)];
}

class MinMaxGrid {
  public:
    // The brick sizes B (cells per axis) the renderer uses: see brick_size_for().
    static constexpr int kFineBrick = 4, kCoarseBrick = 8;

    MinMaxGrid() = default;
    MinMaxGrid(const Volume& volume, FilterTaps taps, int brick_size);
    // One brick with the range [-inf, inf], whatever the volume: nothing is ever skipped.
    static MinMaxGrid unbounded();

    int brick_size() const { return brick_size_; }
    Vec3i bricks() const { return bricks_; }
    int brick_count() const { return bricks_.x * bricks_.y * bricks_.z; }
    int index(int bx, int by, int bz) const {
        return bx + bricks_.x * (by + bricks_.y * bz);
    }
    // The range of brick `index`; [-inf, inf] if the brick holds a NaN.
    ValueRange range(int index) const { return ranges_[std::size_t(index)]; }

    // Per brick, whether any table entry that its range (widened by `overshoot`) maps to
    // is visible: `entries(range)` gives the EntrySpan of a range, and `visible_before[i]`
    // counts the visible entries before entry i (one element more than the table).
    template <typename Entries>
    LargeArray<std::uint8_t> classify(float overshoot, Entries entries,
                                      const std::vector<int>& visible_before) const {
        LargeArray<std::uint8_t> visible(ranges_.size());
        for (std::size_t i = 0; i < ranges_.size(); ++i) {
            visible[i] =
                any_visible(entries(widened(ranges_[i], overshoot)), visible_before);
        }
        return visible;
    }

  private:
    int brick_size_ = 1;
    Vec3i bricks_{0, 0, 0};
    LargeArray<ValueRange> ranges_;
};

namespace detail {

// The codes of cell_codes() (below) for the bricks in the slabs [bz_begin, bz_end). A
// cell c reads the voxels [c - before, c - before + width) along each axis.
template <typename T, int before, int width, int Bits, typename Code>
void cell_codes(const Volume& volume, const MinMaxGrid& grid,
                std::span<const std::uint8_t> candidate, float overshoot,
                const Code& code, int bz_begin, int bz_end,
                LargeArray<std::uint32_t>& out) {
    constexpr int B = MinMaxGrid::kFineBrick;
    static_assert(B * B * B == 64,
                  "the 64 codes of a brick fill 2 Bits words of 32 bits");
    constexpr int kWords = 2 * Bits, kPerWord = 32 / Bits;
    constexpr int kSpan = B + width - 1;  // the voxels a brick's cells read, per axis
    const T* v = volume.data<T>();
    const Vec3i d = volume.dims();
    const Vec3i bricks = grid.bricks();
    // The voxels, then their ranges over `width` neighbours along x, then y, then z.
    float voxels[kSpan][kSpan][kSpan];
    float lo_x[kSpan][kSpan][B], hi_x[kSpan][kSpan][B];
    float lo_y[kSpan][B][B], hi_y[kSpan][B][B];
    for (int bz = bz_begin; bz < bz_end; ++bz)
        for (int by = 0; by < bricks.y; ++by)
            for (int bx = 0; bx < bricks.x; ++bx) {
                const int b = grid.index(bx, by, bz);
                if (!candidate[std::size_t(b)]) continue;
                std::uint32_t* words = &out[kWords * std::size_t(b)];
                const ValueRange r = grid.range(b);
                if (!std::isfinite(r.max - r.min)) {
                    std::fill(words, words + kWords, ~std::uint32_t(0));
                    continue;
                }
                auto voxel_at = [&](int brick, int i, int axis) {
                    return std::clamp(brick * B - before + i, 0, d[axis] - 1);
                };
                int xs[kSpan];
                for (int i = 0; i < kSpan; ++i) xs[i] = voxel_at(bx, i, 0);
                for (int k = 0; k < kSpan; ++k)
                    for (int j = 0; j < kSpan; ++j) {
                        const T* row =
                            v + volume.index(0, voxel_at(by, j, 1), voxel_at(bz, k, 2));
                        for (int i = 0; i < kSpan; ++i)
                            voxels[k][j][i] = float(row[xs[i]]);
                    }
                for (int k = 0; k < kSpan; ++k)
                    for (int j = 0; j < kSpan; ++j)
                        for (int c = 0; c < B; ++c) {
                            float lo = voxels[k][j][c], hi = lo;
                            for (int t = 1; t < width; ++t) {
                                lo = std::min(lo, voxels[k][j][c + t]);
                                hi = std::max(hi, voxels[k][j][c + t]);
                            }
                            lo_x[k][j][c] = lo, hi_x[k][j][c] = hi;
                        }
                for (int k = 0; k < kSpan; ++k)
                    for (int cy = 0; cy < B; ++cy)
                        for (int cx = 0; cx < B; ++cx) {
                            float lo = lo_x[k][cy][cx], hi = hi_x[k][cy][cx];
                            for (int t = 1; t < width; ++t) {
                                lo = std::min(lo, lo_x[k][cy + t][cx]);
                                hi = std::max(hi, hi_x[k][cy + t][cx]);
                            }
                            lo_y[k][cy][cx] = lo, hi_y[k][cy][cx] = hi;
                        }
                float lo_cell[B * B * B], hi_cell[B * B * B];
                for (int cz = 0; cz < B; ++cz)
                    for (int cy = 0; cy < B; ++cy)
                        for (int cx = 0; cx < B; ++cx) {
                            float lo = lo_y[cz][cy][cx], hi = hi_y[cz][cy][cx];
                            for (int t = 1; t < width; ++t) {
                                lo = std::min(lo, lo_y[cz + t][cy][cx]);
                                hi = std::max(hi, hi_y[cz + t][cy][cx]);
                            }
                            lo_cell[cx + B * (cy + B * cz)] = lo;
                            hi_cell[cx + B * (cy + B * cz)] = hi;
                        }
                for (int w = 0; w < kWords; ++w) {
                    std::uint32_t word = 0;
                    for (int i = 0; i < kPerWord; ++i) {
                        const int cell = kPerWord * w + i;
                        word |= std::uint32_t(code(
                                    widened({lo_cell[cell], hi_cell[cell]}, overshoot)))
                                << (Bits * i);
                    }
                    words[w] = word;
                }
            }
}

}  // namespace detail

// Per cell of the bricks of a grid of MinMaxGrid::kFineBrick^3 = 64 cells, a code of
// `Bits` bits (1 or 2) that `code` gives the range the cell can reconstruct to, so that
// a packet in a brick that it cannot step over can tell the samples it need not
// reconstruct. Per brick 2 Bits 32-bit words: cell (x, y, z) with i = x + 4 y + 16 z has
// the bits [Bits i, Bits (i + 1)) of the brick's words taken as one number, low bits
// first; a cell being the one the tri-linear filter reads (Grid::linear_cell()). A
// cell's range is taken over the voxels a sample in it reads (`taps`, clamped into the
// volume as the filters clamp them) and widened by `overshoot` as a brick's is. Only the
// bricks `candidate` marks are looked at; the others have every code 0. Bricks whose
// range is unbounded (a NaN) have every bit set.
template <int Bits, typename Code>
LargeArray<std::uint32_t> cell_codes(const Volume& volume, FilterTaps taps,
                                     const MinMaxGrid& grid,
                                     std::span<const std::uint8_t> candidate,
                                     float overshoot, const Code& code) {
    static_assert(Bits == 1 || Bits == 2);
    LargeArray<std::uint32_t> words(2 * Bits * std::size_t(grid.brick_count()), 0);
    parallel_ranges(grid.bricks().z, [&](int z0, int z1) {
        visit_voxel_type(volume.type(), [&](auto tag) {
            using T = decltype(tag);
            if (taps == FilterTaps::Cubic)
                detail::cell_codes<T, 1, 4, Bits>(volume, grid, candidate, overshoot,
                                                  code, z0, z1, words);
            else
                detail::cell_codes<T, 0, 2, Bits>(volume, grid, candidate, overshoot,
                                                  code, z0, z1, words);
        });
    });
    return words;
}

// The cell masks of compositing: the one-bit cell_codes() of whether a cell can
// reconstruct to a value that `shows` accepts.
template <typename Shows>
LargeArray<std::uint32_t> visible_cells(const Volume& volume, FilterTaps taps,
                                        const MinMaxGrid& grid,
                                        std::span<const std::uint8_t> candidate,
                                        float overshoot, const Shows& shows) {
    return cell_codes<1>(volume, taps, grid, candidate, overshoot,
                         [&](ValueRange r) { return std::uint32_t(shows(r)); });
}

}  // namespace volvis
