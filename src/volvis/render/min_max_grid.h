// MinMaxGrid: the range of voxel values each brick of B^3 cells can reconstruct to,
// derived once per volume, so that a frame can tell which bricks its transfer function, iso
// value or running maximum makes empty and step over them (empty-space skipping).
//
// Brick b covers the cells [b B, (b + 1) B) on each axis. Its range is taken over
// the voxels those cells' filter taps read (the cells' corners, and for tri-cubic
// reconstruction one voxel more on every side) plus one voxel on every side for sample
// positions that rounding puts a hair outside the brick. So it bounds the filter anywhere
// in the brick; tri-cubic reconstruction can overshoot its taps, by as much as
// cubic_overshoot() says.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "volvis/render/lookup_tables.h"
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
std::vector<std::uint8_t> brick_distances(Vec3i dims,
                                          const std::vector<std::uint8_t>& stop);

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
    std::vector<std::uint8_t> classify(float overshoot, Entries entries,
                                       const std::vector<int>& visible_before) const {
        std::vector<std::uint8_t> visible(ranges_.size());
        for (std::size_t i = 0; i < ranges_.size(); ++i) {
            visible[i] =
                any_visible(entries(widened(ranges_[i], overshoot)), visible_before);
        }
        return visible;
    }

  private:
    int brick_size_ = 1;
    Vec3i bricks_{0, 0, 0};
    std::vector<ValueRange> ranges_;
};

// Which cells of the bricks of a grid of MinMaxGrid::kFineBrick^3 = 64 cells can
// reconstruct to a value that `shows` accepts, so that a packet in a visible brick can
// tell the samples that composite nothing without reconstructing them. Per brick two
// 32-bit words: bit i of word h is the brick's cell (x, y, z) with x + 4 y + 16 z = 32 h
// + i, a cell being the one the tri-linear filter reads (Grid::linear_cell()). A cell's
// range is taken over the voxels a sample in it reads (`taps`, clamped into the volume
// as the filters clamp them) and widened by `overshoot` as a brick's is. Only the bricks
// `candidate` marks are looked at; the others have no cell set. Bricks whose range is
// unbounded (a NaN) have every cell set.
std::vector<std::uint32_t> visible_cells(const Volume& volume, FilterTaps taps,
                                         const MinMaxGrid& grid,
                                         const std::vector<std::uint8_t>& candidate,
                                         float overshoot,
                                         const std::function<bool(ValueRange)>& shows);

}  // namespace volvis
