// Ambient occlusion from a precomputed occlusion volume (after Hernell et al. 2010 and
// the obscurances of Zhukov et al. 1998, much simplified): how much of a node's
// neighbourhood is filled beyond the half that a flat surface fills.
#pragma once

#include "volvis/render/lighting_volume.h"

namespace volvis {

// At each node of `depths` (optical_depths()): with m the mean opacity per reference step
// over the cube of nodes within `radius` voxels of it (at least one node; outside the
// volume clear), clamp(2 m - 1, 0, 1). A point on a flat wall sees its outer half-space
// open, a hemisphere about its normal, and half its cube filled: 0. Empty surroundings
// give 0, the inside of a concave cavity more the deeper it lies, the inside of matter 1.
NodeGrid ambient_occlusion(const NodeGrid& depths, float radius);

}  // namespace volvis
