// render() works on finite voxels: a NaN or infinite voxel would turn the samples,
// gradients and shading around it into NaN pixels. So what volvis renders (`volvis
// render`, `volvis bench`, the viewer) first goes through make_voxels_finite; `info` and
// `convert` keep the file's voxels as they are.
#pragma once

#include <cstdint>

#include "volvis/volume/volume.h"

namespace volvis {

// Makes a float volume's voxels finite: NaN (no data) and -infinity become the lowest
// finite value, which every transfer-function preset makes transparent, and +infinity
// the highest. The value range, which covers the finite voxels only, stays the same.
// Returns the number of voxels changed; integer volumes are left alone.
std::uint64_t make_voxels_finite(Volume& volume);

}  // namespace volvis
