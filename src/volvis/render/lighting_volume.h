// LightingVolume: what shadows and ambient occlusion scale a shaded sample's colour by,
// computed once per frame on a coarse grid of nodes over the volume and interpolated
// tri-linearly at the samples.
//
// Of the two known designs for volumetric shadows, a shadow ray marched from every shaded
// sample towards the light, or a light volume computed once per light and transfer
// function and read at every sample, this is the second: its cost does not grow with the
// image or with the samples a ray composites, and a sample pays one tri-linear lookup
// (docs/performance.md has the measurements). The grid has at most kMaxLightNodes nodes
// along its longest axis, every `stride` voxels: shadows and occlusion vary more slowly
// than the voxels, and the frame pays for the grid whatever the image's size.
#pragma once

#include <optional>
#include <vector>

#include "volvis/util/color.h"
#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"

namespace volvis {

struct Frame;
class Volume;

inline constexpr int kMaxLightNodes = 64;

// A scalar on nodes every `stride` voxels: node (i, j, k) lies at voxel index (i, j, k)
// times the stride.
struct NodeGrid {
    Vec3i nodes{0, 0, 0};
    int stride = 1;
    std::vector<float> values;

    NodeGrid() = default;
    NodeGrid(Vec3i nodes, int stride)
        : nodes(nodes),
          stride(stride),
          values(std::size_t(nodes.x) * nodes.y * nodes.z) {}
    // The nodes and stride for a volume of `dims` voxels: at most kMaxLightNodes along
    // an axis, one for each stride of voxels about it.
    static NodeGrid covering(Vec3i dims);

    std::size_t index(int i, int j, int k) const {
        return std::size_t(i) +
               std::size_t(nodes.x) * (std::size_t(j) + std::size_t(nodes.y) * k);
    }
    float& at(int i, int j, int k) { return values[index(i, j, k)]; }
    float at(int i, int j, int k) const { return values[index(i, j, k)]; }
    // Tri-linear interpolation at voxel index position p, clamped to the nodes. Written
    // as nested lerps, so that equal corners give their value exactly.
    float interpolate(Vec3f p) const;
    // The same for kLanes positions.
    simd::Float interpolate(simd::Float x, simd::Float y, simd::Float z) const;
};

// The factor at each node: (1 - s (1 - T)) (1 - a O), T the transmittance towards the
// light (shadows.h) and O the occlusion (ambient_occlusion.h), s and a their strengths.
class LightingVolume {
  public:
    // For the frame's scene (resolved), which must light by volume
    // (ShadingSettings::lit_by_volume()) in composite or isosurface mode, over `volume`.
    LightingVolume(const Frame& frame, const Volume& volume);

    float factor(Vec3f p) const { return factors_.interpolate(p); }
    simd::Float factor(simd::Float x, simd::Float y, simd::Float z) const {
        return factors_.interpolate(x, y, z);
    }
    // The colour of a sample at p, lit.
    Rgb lit(Rgb color, Vec3f p) const {
        const float f = factor(p);
        return {color.r * f, color.g * f, color.b * f};
    }

  private:
    NodeGrid factors_;
};

// The optical depth per reference step (one voxel of the smallest spacing) at each node:
// the mean over the voxels nearest the node (within half a stride below it, less than
// half a stride above) of -ln(1 - alpha), alpha the opacity of the
// voxel's value per reference step; in isosurface mode the voxels above the iso value
// are opaque and the others clear. Opacity 1 is taken as transmitting
// kOpaqueTransmittance per step.
inline constexpr float kOpaqueTransmittance = 1e-4f;
NodeGrid optical_depths(const Frame& frame, const Volume& volume);

}  // namespace volvis
