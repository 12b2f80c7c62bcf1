// Semi-automatic transfer functions that pick the boundaries between materials (Kindlmann
// and Durkin 1998), from the histogram volume (histogram_volume.h).
//
// Across a boundary blurred by a Gaussian of standard deviation sigma, the value runs
// from one material's to the other's, the gradient magnitude f' peaks half way and the
// second derivative f'' along the gradient is f'' = -x f' / sigma^2 at distance x from
// the boundary's centre. So the position of a value v relative to the boundary is
//     p(v) = -sigma^2 h(v) / g(v),
// with g(v) and h(v) the mean f' and f'' of the voxels of value v, and an opacity
// alpha(v) = b(p(v)) that is high where p is near 0 makes the boundaries, and only them,
// visible. sigma follows from the same model: f'' ranges over +-f'max / (sigma sqrt(e)),
// so sigma = 2 max g / (sqrt(e) (max h - min h)).
#pragma once

#include <vector>

#include "volvis/transfer/histogram_volume.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"

namespace volvis {

// Values whose mean gradient is below this fraction of the largest mean gradient are
// inside a material (their gradient is noise) and get no opacity: KD's g threshold.
inline constexpr float kBoundaryGradientThreshold = 0.1f;

struct BoundaryAnalysis {
    ValueRange range;
    float sigma = 0.f;         // voxels
    std::vector<float> value;  // the value bins' centres
    // p(v) in voxels; +infinity where no boundary (the mean gradient is below the
    // threshold) or no voxel has the value.
    std::vector<float> distance;
    // alpha(v) in [0, max_opacity]; where no voxel has the value, interpolated between
    // the nearest values that voxels have.
    std::vector<float> opacity;
    // The values where the opacity has a local maximum, one per boundary found, in
    // increasing order, and the value interval each boundary's opacity covers.
    std::vector<float> boundaries;
    std::vector<ValueRange> boundary_extents;
};

// The boundary emphasis function b: a tent over p of half-width `width` voxels (sigma when
// 0), reaching `max_opacity` at p = 0.
BoundaryAnalysis analyze_boundaries(const HistogramVolume& histogram,
                                    float max_opacity = 0.5f, float width = 0.f);
BoundaryAnalysis analyze_boundaries(const Volume& volume);

// The opacity function alpha(v) as a 1D transfer function, coloured from a warm tone at
// the lowest value to white at the highest (`volvis render --tf auto`, the viewer's
// "boundaries" preset).
TransferFunction1D boundary_transfer_function(const BoundaryAnalysis& analysis);
// A triangle widget on each boundary (its apex at the boundary's value, as wide at the
// largest gradient as the boundary's extent), coloured as above: the "boundaries" preset
// of the 2D function.
TransferFunction2D boundary_transfer_function_2d(const BoundaryAnalysis& analysis);

}  // namespace volvis
