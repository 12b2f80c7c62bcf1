#include "volvis/render/brick_classification.h"

#include <algorithm>
#include <cmath>

#include "volvis/render/frame.h"

namespace volvis {

int cell_dilation_for(const Scene& scene) {
    if (!preintegrates(scene)) return 0;
    return int(std::ceil(scene.sampling.step)) / 2;
}

BrickClassification classification_key(const Frame& frame) {
    BrickClassification key;
    key.grid = frame.grid;
    key.mode = frame.scene.mode;
    key.cell_dilation = cell_dilation_for(frame.scene);
    auto count = [&key](int entries, auto visible) {
        key.visible_before.assign(std::size_t(entries) + 1, 0);
        for (int i = 0; i < entries; ++i)
            key.visible_before[std::size_t(i) + 1] =
                key.visible_before[std::size_t(i)] + visible(i);
    };
    if (key.mode == RenderMode::Isosurface) key.iso = *frame.scene.iso.value;
    if (key.mode == RenderMode::Composite)
        count(LookupTable1D::kSize,
              [&](int i) { return frame.lut.corrected_alpha(i) > 0.f; });
    if (key.mode == RenderMode::TransferFunction2D)
        count(LookupTable2D::kValues, [&](int i) {
            for (int j = 0; j < LookupTable2D::kGradients; ++j)
                if (frame.lut2d.entry(i, j).a > 0.f) return true;
            return false;
        });
    return key;
}

namespace {

// Per brick what the frame's mode needs to know to step over it: whether the transfer
// function gives any value it holds some opacity (composite, 2D), its maximum (MIP), or
// on which side of the iso value it lies (isosurface); and the distance fields of the
// mode. `c` holds the key on entry.
void classify_bricks(const Frame& frame, BrickClassification& c) {
    auto range = [&frame](int brick) { return frame.grid->range(brick); };
    const Vec3i dims = frame.grid->bricks();
    const int bricks = frame.grid->brick_count();
    c.brick_grid = {dims, float(frame.grid->brick_size())};
    switch (c.mode) {
        case RenderMode::Mip: {
            c.brick_max.resize(std::size_t(bricks));
            for (int b = 0; b < bricks; ++b) c.brick_max[std::size_t(b)] = range(b).max;
            c.level_min = frame.range.min;
            c.level_width =
                (frame.range.max - frame.range.min) / BrickClassification::kMipLevels;
            // Level 0 is the volume's minimum, which every brick reaches.
            c.reaching_distance.assign(
                std::size_t(BrickClassification::kMipLevels) * std::size_t(bricks), 0);
            LargeArray<std::uint8_t> stop(static_cast<std::size_t>(bricks));
            for (int level = 1; level < BrickClassification::kMipLevels; ++level) {
                const float threshold = c.level_threshold(float(level));
                for (int b = 0; b < bricks; ++b)
                    stop[std::size_t(b)] = c.brick_max[std::size_t(b)] >= threshold;
                LargeArray<std::uint8_t> distance = brick_distances(dims, stop);
                std::copy(distance.begin(), distance.end(),
                          c.reaching_distance.begin() +
                              std::ptrdiff_t(level) * std::ptrdiff_t(bricks));
            }
            break;
        }
        case RenderMode::Isosurface: {
            c.iso_side.resize(std::size_t(bricks));
            for (int b = 0; b < bricks; ++b) {
                ValueRange r = range(b);
                c.iso_side[std::size_t(b)] = r.max < c.iso ? -1 : (r.min > c.iso ? 1 : 0);
            }
            LargeArray<std::uint8_t> stop(c.iso_side.size());
            for (int b = 0; b < bricks; ++b) stop[std::size_t(b)] = c.iso_side[b] != -1;
            c.below_distance = brick_distances(dims, stop);
            for (int b = 0; b < bricks; ++b) stop[std::size_t(b)] = c.iso_side[b] != 1;
            c.above_distance = brick_distances(dims, stop);
            break;
        }
        case RenderMode::Composite:
            c.visible = frame.grid->classify(
                [&](ValueRange r) { return frame.lut.entries(r); }, c.visible_before);
            c.clear_distance = brick_distances(dims, c.visible);
            break;
        case RenderMode::TransferFunction2D:
            c.visible = frame.grid->classify(
                [&](ValueRange r) { return frame.lut2d.value_entries(r); },
                c.visible_before);
            c.clear_distance = brick_distances(dims, c.visible);
            break;
        case RenderMode::Slicer:
        case RenderMode::PathTrace:  // majorants per frame (integrators/pathtrace.cpp)
            break;
    }
}

// Whether packets would tell the samples they need not reconstruct from the codes of
// the cells in the bricks they cannot step over (bricks of 4^3 cells): compositing the
// clear cells of visible bricks, isosurfaces the cells wholly on one side of the iso
// value. The codes are made when a classification serves a second frame: they take a
// pass over the taps of those bricks (BM_Edit measures it), which a single frame, or a
// transfer function or iso value being edited, would not win back.
bool wants_cell_codes(const Frame& frame) {
    if (frame.grid->brick_size() != MinMaxGrid::kFineBrick) return false;
    switch (frame.scene.mode) {
        case RenderMode::Composite:
            return true;
        case RenderMode::Isosurface:
            // Nearest reconstruction costs no more than reading a cell's code.
            return frame.scene.sampling.interpolation != Interpolation::Nearest;
        default:
            return false;
    }
}

// The cell codes of BrickClassification for classification `c` of `frame`.
void add_cell_codes(const Frame& frame, const Volume& volume, BrickClassification& c) {
    if (c.mode == RenderMode::Composite) {
        c.cells = visible_cells(volume, *frame.grid, c.visible, [&](ValueRange r) {
            return any_visible(frame.lut.entries(r), c.visible_before);
        });
        if (c.cell_dilation > 0)
            c.cells = dilated_cells(c.cells, c.brick_grid.dims, c.cell_dilation);
        return;
    }
    LargeArray<std::uint8_t> spanned(c.iso_side.size());
    for (std::size_t b = 0; b < spanned.size(); ++b) spanned[b] = c.iso_side[b] == 0;
    c.cells = cell_codes<2>(volume, *frame.grid, spanned, [iso = c.iso](ValueRange r) {
        if (r.max < iso) return BrickClassification::kIsoBelow;
        return r.min > iso ? 0u : BrickClassification::kIsoSpanned;
    });
}

}  // namespace

std::shared_ptr<const BrickClassification> classify(
    const Frame& frame, const Volume& volume,
    std::shared_ptr<const BrickClassification> previous) {
    BrickClassification key = classification_key(frame);
    if (previous && previous->made_for(key)) {
        if (!wants_cell_codes(frame) || !previous->cells.empty()) return previous;
        auto refined = std::make_shared<BrickClassification>(*previous);
        add_cell_codes(frame, volume, *refined);
        return refined;
    }
    auto made = std::make_shared<BrickClassification>(std::move(key));
    classify_bricks(frame, *made);
    return made;
}

// Compositing and isosurfaces leap over clear cubes of bricks by their distance fields,
// which small bricks make tighter. MIP tests its bricks every few samples against bounds
// that change along the ray: tri-linearly, finer bricks spare samples but not time, for
// eight times the bricks to classify; a tri-cubic sample costs enough that the samples
// spared pay (the comparison views of bench/vtk_compare measure it).
int brick_size_for(const Scene& scene) {
    if (scene.mode != RenderMode::Mip) return MinMaxGrid::kFineBrick;
    return scene.sampling.interpolation == Interpolation::Cubic
               ? MinMaxGrid::kFineBrick
               : MinMaxGrid::kCoarseBrick;
}

}  // namespace volvis
