// MinMaxGrid: the range of values each brick of B^3 cells can reconstruct to, derived
// once per volume and filter, so that a frame can tell which bricks its transfer
// function, iso value or running maximum makes empty and step over them (empty-space
// skipping).
//
// Brick b covers the cells [b B, (b + 1) B) on each axis. Its range is that of the
// reconstruction in those cells (CellRanges: their corners, or for tri-cubic
// reconstruction the Bernstein coefficients of its polynomial in each cell) and in one
// cell more on every side, for sample positions that rounding puts a hair outside the
// brick, widened for the filters' float rounding. So it bounds the filter anywhere in
// the brick. cell_codes() looks inside the bricks that a frame cannot step over, at the
// cells one by one.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "volvis/render/cell_ranges.h"
#include "volvis/render/lookup_tables.h"
#include "volvis/util/large_arrays.h"
#include "volvis/util/thread_pool.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

// How far the filters' float rounding can take a reconstruction beyond its exact value,
// for a volume whose values lie in `volume_range`: a tri-cubic sample sums 64 products of
// taps and weights whose magnitudes sum to at most 3.4 (for a Keys parameter in [-1, 0];
// 2.6 for a = -0.75), each rounding by a few parts in 10^7 of its size, so 10^-4 of the
// largest magnitude holds with room to spare.
inline float rounding_margin(ValueRange volume_range) {
    const float m =
        1e-4f * std::max(std::abs(volume_range.min), std::abs(volume_range.max));
    return std::isfinite(m) ? m + 1e-30f : 0.f;
}

// A range widened by `margin` on either side.
inline ValueRange widened(ValueRange r, float margin) {
    if (!std::isfinite(r.max - r.min)) return r;
    return {r.min - margin, r.max + margin};
}

// Per cell of a grid of `dims` cells (x fastest), the Chebyshev distance in cells to the
// nearest cell where `stop` is not 0, capped at kFarthestBrick: a packet of rays at distance
// D crosses no stop cell before it leaves the cube of cells within D - 1 of its own.
constexpr int kFarthestBrick = 16;
LargeArray<std::uint8_t> brick_distances(Vec3i dims, std::span<const std::uint8_t> stop);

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
    // `cubic_a` is the Keys parameter of tri-cubic reconstruction (FilterTaps::Cubic).
    MinMaxGrid(const Volume& volume, FilterTaps taps, int brick_size,
               float cubic_a = -0.75f);
    // One brick with the range [-inf, inf], whatever the volume: nothing is ever skipped.
    static MinMaxGrid unbounded();

    int brick_size() const { return brick_size_; }
    Vec3i bricks() const { return bricks_; }
    int brick_count() const { return bricks_.x * bricks_.y * bricks_.z; }
    int index(int bx, int by, int bz) const {
        return bx + bricks_.x * (by + bricks_.y * bz);
    }
    // The range of brick `index` (widened by margin()); [-inf, inf] if the brick holds a
    // NaN.
    ValueRange range(int index) const { return ranges_[std::size_t(index)]; }
    // What the ranges are widened by for the filters' rounding: rounding_margin().
    float margin() const { return margin_; }
    // The reconstruction the ranges are of.
    FilterTaps taps() const { return taps_; }
    float cubic_a() const { return cubic_a_; }

    // Per brick, whether any table entry that its range maps to is visible:
    // `entries(range)` gives the EntrySpan of a range, and `visible_before[i]` counts the
    // visible entries before entry i (one element more than the table).
    template <typename Entries>
    LargeArray<std::uint8_t> classify(Entries entries,
                                      const std::vector<int>& visible_before) const {
        LargeArray<std::uint8_t> visible(ranges_.size());
        for (std::size_t i = 0; i < ranges_.size(); ++i)
            visible[i] = any_visible(entries(ranges_[i]), visible_before);
        return visible;
    }

  private:
    int brick_size_ = 1;
    Vec3i bricks_{0, 0, 0};
    float margin_ = 0.f;
    FilterTaps taps_ = FilterTaps::Corners;
    float cubic_a_ = -0.75f;
    LargeArray<ValueRange> ranges_;
};

namespace detail {

// The codes of cell_codes() (below) of the candidate bricks in slab bz, each from the
// CellRanges of its block of cells, which reads only the brick's taps. Where the
// candidates are few this is far less than a pass over the planes of cells of their
// slabs, for both filters: it is most of what the second frame after an edit costs (see
// BM_Edit in bench/kernels_benchmark.cpp).
template <int Bits, typename Code>
void slab_cell_codes(const CellRanges& cell_ranges, const MinMaxGrid& grid,
                     std::span<const std::uint8_t> candidate, const Code& code, int bz,
                     LargeArray<std::uint32_t>& out) {
    constexpr int B = MinMaxGrid::kFineBrick;
    static_assert(B == CellRanges::kBlock);
    constexpr int kWords = 2 * Bits, kPerWord = 32 / Bits;
    const Vec3i bricks = grid.bricks();
    float lo[B * B * B], hi[B * B * B];
    for (int by = 0; by < bricks.y; ++by)
        for (int bx = 0; bx < bricks.x; ++bx) {
            const int b = grid.index(bx, by, bz);
            if (!candidate[std::size_t(b)]) continue;  // its codes stay 0
            std::uint32_t* words = &out[kWords * std::size_t(b)];
            const ValueRange r = grid.range(b);
            if (!std::isfinite(r.max - r.min)) {  // a NaN: every bit set
                std::fill(words, words + kWords, ~std::uint32_t(0));
                continue;
            }
            cell_ranges.block({bx * B, by * B, bz * B}, lo, hi);
            for (int w = 0; w < kWords; ++w) {
                std::uint32_t word = 0;
                for (int i = 0; i < kPerWord; ++i) {
                    const int cell = kPerWord * w + i;
                    word |=
                        std::uint32_t(code(widened({lo[cell], hi[cell]}, grid.margin())))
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
// cell's range is its CellRanges range for the grid's reconstruction, widened by the
// grid's margin; a brick's cells beyond the volume's last take the codes of the
// last. Only the bricks `candidate` marks are looked at; the others have every code 0.
// Bricks whose range is unbounded (a NaN) have every bit set.
template <int Bits, typename Code>
LargeArray<std::uint32_t> cell_codes(const Volume& volume, const MinMaxGrid& grid,
                                     std::span<const std::uint8_t> candidate,
                                     const Code& code) {
    static_assert(Bits == 1 || Bits == 2);
    static_assert(
        MinMaxGrid::kFineBrick * MinMaxGrid::kFineBrick * MinMaxGrid::kFineBrick == 64,
        "the 64 codes of a brick fill 2 Bits words of 32 bits");
    LargeArray<std::uint32_t> words(2 * Bits * std::size_t(grid.brick_count()), 0);
    // The slabs dealt out in turn: the candidates cluster where the matter is, and
    // halves of the volume would leave one thread with more of them (see BM_Edit in
    // bench/kernels_benchmark.cpp).
    const int slabs = grid.bricks().z;
    const int threads = std::clamp(slabs, 1, default_thread_count());
    const CellRanges cell_ranges(volume, grid.taps(), grid.cubic_a());
    ThreadPool::shared().run(threads, [&](int t) {
        for (int bz = t; bz < slabs; bz += threads)
            detail::slab_cell_codes<Bits>(cell_ranges, grid, candidate, code, bz, words);
    });
    return words;
}

// The cell masks of compositing: the one-bit cell_codes() of whether a cell can
// reconstruct to a value that `shows` accepts.
template <typename Shows>
LargeArray<std::uint32_t> visible_cells(const Volume& volume, const MinMaxGrid& grid,
                                        std::span<const std::uint8_t> candidate,
                                        const Shows& shows) {
    return cell_codes<1>(volume, grid, candidate,
                         [&](ValueRange r) { return std::uint32_t(shows(r)); });
}

// The cell masks of visible_cells() of a grid of `bricks` bricks, dilated by `radius`
// cells: a cell is set where a cell within Chebyshev distance `radius` of it is, in its
// brick or in another.
LargeArray<std::uint32_t> dilated_cells(std::span<const std::uint32_t> cells,
                                        Vec3i bricks, int radius);

}  // namespace volvis
