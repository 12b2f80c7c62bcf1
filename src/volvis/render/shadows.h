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

// exp(-integral of the extinction) from each node of `depths` (optical_depths()) to where
// the path towards the light leaves the volume of `dims` voxels spaced `spacing`, or
// reaches a point light. The integral is a midpoint sum, one step a node's stride of the
// smallest spacing, from a step and a half on: a node is not shadowed by the matter of
// its own cell, so a surface does not shadow itself.
NodeGrid shadow_transmittance(const NodeGrid& depths, Vec3i dims, Vec3f spacing,
                              const ShadowLight& light);

}  // namespace volvis
