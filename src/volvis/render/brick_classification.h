// BrickClassification: what a frame's mode knows of the volume's bricks to step over
// empty space, and the policy by which a frame takes over the last frame's.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "volvis/render/min_max_grid.h"
#include "volvis/scene/scene.h"
#include "volvis/util/large_arrays.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

struct Frame;

// Cubic cells `size` voxels wide, dims of them along the axes, cell (0, 0, 0) at the
// origin of index space.
struct CellGrid {
    Vec3i dims{1, 1, 1};
    float size = 1.f;
};

// What a frame's mode knows of the bricks to step over empty space. It depends on the
// grid (which the filter and the mode choose), the mode and what the scene classifies by
// (the visible table entries, the iso value), not on the camera: a caller keeps the
// last one, which the next frame takes over if it would classify alike (a turning
// camera).
struct BrickClassification {
    // What it was made for.
    // The volume's grid for the frame's filter, kept while the classification is.
    std::shared_ptr<const MinMaxGrid> grid{};
    RenderMode mode = RenderMode::Composite;
    std::vector<int> visible_before;  // composite, 2D: visible table entries before each
    float iso = 0.f;
    // Pre-integrated compositing: how many cells the cell codes of visible cells are
    // dilated by (cell_dilation_for()).
    int cell_dilation = 0;

    LargeArray<std::uint8_t> visible;  // composite, 2D: the transfer function shows it
    LargeArray<float> brick_max;       // MIP: the brightest value each brick can hold
    // Isosurfaces: per brick -1 (wholly below the iso value), 1 (wholly above) or 0.
    LargeArray<std::int8_t> iso_side;
    // The bricks as a cell grid, and per brick how far (in bricks, Chebyshev distance,
    // capped) the nearest brick is that a packet may not step over: a visible one for
    // compositing, one not wholly below or not wholly above the iso value for lanes
    // below or above it. A lane at distance D crosses no such brick before it leaves
    // the cube of bricks within D - 1 of its own.
    CellGrid brick_grid;
    LargeArray<std::uint8_t> clear_distance, below_distance, above_distance;
    // Per cell of the bricks that a packet cannot step over, what it can reconstruct
    // to (cell_codes()); empty until the classification serves a second frame
    // (wants_cell_codes()). Compositing: one bit, whether a visible value. Isosurfaces:
    // two, kIsoSpanned where it can reach the iso value, else kIsoBelow where it lies
    // wholly below it (neither: wholly above).
    LargeArray<std::uint32_t> cells;
    static constexpr std::uint32_t kIsoSpanned = 1, kIsoBelow = 2;
    // MIP: for each of kMipLevels thresholds (level j at level_min + j level_width, the
    // volume's range in equal steps), per brick the distance as above to the nearest
    // brick whose maximum reaches it, level after level. A lane that can gain nothing
    // below a threshold leaves the cube of bricks that lie below it in one step.
    static constexpr int kMipLevels = 8;
    float level_min = 0.f, level_width = 0.f;
    LargeArray<std::uint8_t> reaching_distance;
    // The threshold of level `level` (a float, or one per lane): one expression where
    // the fields are made and where a lane picks its level, so the two round alike.
    template <typename F>
    F level_threshold(F level) const {
        return level_min + level * level_width;
    }

    bool made_for(const BrickClassification& key) const {
        return grid == key.grid && mode == key.mode && iso == key.iso &&
               visible_before == key.visible_before && cell_dilation == key.cell_dilation;
    }
};

// The bricks' size in cells for the scene's mode and filter (MinMaxGrid::kFineBrick or
// kCoarseBrick).
int brick_size_for(const Scene& scene);

// How many cells the codes of visible cells are dilated by for `scene`. A packet skips a
// pair of samples whose cells are clear (integrators/composite.cpp), and with them the
// pre-integrated segment between the two. That segment is clear where no value between
// its ends is visible, which holds where a chain of clear cells joins the cells of its
// ends, each sharing a point with the next: their ranges overlap and span the values
// between the ends. The ends lie at most D = ceil(step) cells apart along each axis
// (the step is in voxels of the smallest spacing), and a chain from one to the other
// runs through cells within D / 2 of one end or the other, which codes dilated by D / 2
// see. At a step of up to one voxel the two cells are neighbours: nothing is dilated.
int cell_dilation_for(const Scene& scene);

// A classification with only what it is made for filled in: the frame's grid, mode, and
// the visible table entries (composite, 2D) or the iso value, and the cell dilation.
BrickClassification classification_key(const Frame& frame);

// The classification of the frame's bricks. Where `previous` was made for the same key
// (a turning camera), it is taken over, and given its cell codes if the mode wants them
// (wants_cell_codes()): a classification that serves a second frame is likely to serve
// many. Else a new one is made.
std::shared_ptr<const BrickClassification> classify(
    const Frame& frame, const Volume& volume,
    std::shared_ptr<const BrickClassification> previous);

}  // namespace volvis
