// Sort-last compositing of the parts' images: the operators that combine two images of
// the same view, and the binary-swap schedule by which N processes combine theirs.
//
// The parts' images travel as fragment buffers, pixels in image order (rows top to
// bottom), each a few floats: premultiplied RGBA for compositing ("over" in the view's
// visibility order of the bricks); RGBA and depth for isosurfaces and the slicer (the
// nearest wins); for MIP the ray's maximum value, 0, 0, whether the ray took a sample,
// and the depth of the maximum (the larger value wins, the nearer one where they tie).
//
// Binary swap (Ma et al. 1994) over the k-d tree of KdSplit: the P groups of bricks take
// log2 P rounds; in round i group g and group g xor 2^i, the two halves of the cut
// above them, each keep one half of the pixels they hold and send the other half to the
// other, and combine what they keep with what they receive, in the order the cut gives.
// Each round moves half the pixels that remain, so a process sends (1 - 1/P) of the
// image in all. A group of two bricks first folds: its second brick sends its whole
// image to the first, which combines them (N not a power of two). The pieces end on the
// groups' first bricks, and rank 0 gathers them.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "volvis/distributed/kd_split.h"
#include "volvis/render/image.h"
#include "volvis/scene/scene.h"

namespace volvis::distributed {

enum class CompositeOp { Over, Nearest, Maximum };

// How the parts' images of a mode combine.
CompositeOp composite_op(RenderMode mode);
// Floats per pixel of the fragment buffers of `op`.
int channels(CompositeOp op);

// The fragments of a part's image (rendered with depth for Nearest and Maximum, and
// with RenderOptions::mip_values for Maximum).
std::vector<float> to_fragments(const Image& image, CompositeOp op);
// The same into `out`, which keeps its storage where it is large enough.
void to_fragments(const Image& image, CompositeOp op, std::vector<float>& out);
// The image of a whole fragment buffer, colours and opacity only (for Maximum, the
// maxima; see color_mip_values()).
Image from_fragments(std::span<const float> fragments, int width, int height,
                     CompositeOp op);
// The same into `out`, which keeps its storage where it has that size already.
void from_fragments(std::span<const float> fragments, int width, int height,
                    CompositeOp op, Image& out);

// Combines `pixels` pixels of `front` with as many of `back` (which lies behind it in the
// view) into `out`, which may be either of them.
void combine(CompositeOp op, const float* front, const float* back, float* out,
             std::size_t pixels);

// Pixels begin .. end - 1 of the image.
struct PixelRange {
    std::size_t begin = 0, end = 0;
    std::size_t size() const { return end - begin; }
    bool operator==(const PixelRange&) const = default;
};

// One round of binary swap for one rank.
struct SwapRound {
    int partner = 0;
    PixelRange keep, give;  // combined here; sent to the partner
    bool front = false;     // whether this rank's pixels lie in front of the partner's
};

// What one rank does to composite its image with the others'.
struct CompositePlan {
    int fold_to = -1;         // the second brick of a group sends its whole image there
    int fold_from = -1;       // the first brick of a group of two receives it first
    bool fold_front = false;  // whether this rank's image lies in front of fold_from's
    std::vector<SwapRound> rounds;
    PixelRange result;  // the finished pixels it holds at the end (none after a fold_to)
};

CompositePlan composite_plan(const KdSplit& split, const VisibilityOrder& order, int rank,
                             std::size_t pixels);

// The finished pixels each rank holds at the end (for gathering them on rank 0).
std::vector<PixelRange> result_ranges(const KdSplit& split, std::size_t pixels);

}  // namespace volvis::distributed
