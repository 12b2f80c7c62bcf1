// One brick of a k-d split rendered as a part of the whole volume: the ghost voxels it
// needs, its render options, and what its process contributes to the whole volume's
// value range and largest gradient.
#pragma once

#include "volvis/distributed/compositing.h"
#include "volvis/distributed/kd_split.h"
#include "volvis/render/render_options.h"
#include "volvis/sample/gradient_field.h"
#include "volvis/scene/scene.h"
#include "volvis/volume/volume.h"

namespace volvis::distributed {

// The ghost voxels around a brick that a part needs for `scene`, so that its samples,
// gradients and isosurface crossings near the brick's faces are those of the whole
// volume: the tri-cubic taps and the central differences of the gradients one voxel
// beyond a sample's cell, one more for positions that rounding puts a hair outside the
// brick, for isosurfaces the one and a half steps before a face that a ray takes and
// for pre-integrated compositing the one step (RenderOptions::part; a step is at most
// `step` voxels along any axis).
int ghost_voxels(const Scene& scene);

// The voxels `box` of `whole` as a volume of their own (with the whole's spacing).
Volume cut_part(const Volume& whole, const VoxelBox& box);

// The range of the finite voxels of a part, {+inf, -inf} where it has none, and the
// range of a whole volume from its parts' (as Volume::range(): {0, 0} where no voxel is
// finite).
ValueRange finite_range(const Volume& part);
ValueRange whole_range(ValueRange combined);

// make_voxels_finite() for a part, with the whole volume's range.
void make_part_finite(Volume& part, ValueRange whole);

// The largest gradient magnitude over the voxels of `brick` (whole-volume indices) of a
// part's gradient field, whose voxel (0, 0, 0) is the whole's `offset`. With ghost voxels
// around the brick its gradients there are the whole volume's, so the largest over all
// bricks is the whole's GradientField::max_magnitude().
float brick_max_gradient(const GradientField& gradients, const VoxelBox& brick,
                         Vec3i offset);

// The options that render brick `brick` of a whole volume of `whole_dims` from a part
// holding the voxels `part_box`, for `mode`: the brick, the part, and what its
// compositing operator needs (depth; MIP maxima).
RenderOptions part_options(RenderOptions options, RenderMode mode, const VoxelBox& brick,
                           const VoxelBox& part_box, Vec3i whole_dims, ValueRange range,
                           float max_gradient);

}  // namespace volvis::distributed
