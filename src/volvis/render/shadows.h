// Volumetric shadows: the transmittance of the volume from each node of a light volume
// towards a directional or a point light (Max 1995, absorption only).
#pragma once

#include <optional>

#include "volvis/render/lighting_volume.h"
#include "volvis/util/vecmath.h"

namespace volvis {

struct ShadowLight {
    Vec3f to_light;                 // world space, unit length: a directional light
    std::optional<Vec3f> position;  // voxel index space: a point light, in place of it
};

// The strides from a node towards the light at which its path starts. A sample on a
// surface interpolates nodes up to a stride or two inside the matter it lies on, and
// their paths must leave that matter, or surfaces would shadow themselves; occluders
// nearer a surface cast no shadow on it.
inline constexpr int kShadowStart = 3;

// exp(-integral of the extinction) from each node of `depths` (optical_depths()) to where
// the path towards the light leaves the volume of `dims` voxels spaced `spacing`, or
// reaches a point light: a midpoint sum, one step a node's stride of the smallest
// spacing, from kShadowStart steps on.
NodeGrid shadow_transmittance(const NodeGrid& depths, Vec3i dims, Vec3f spacing,
                              const ShadowLight& light);

}  // namespace volvis
