#include "volvis/volume/finite_voxels.h"

#include <cmath>

namespace volvis {

std::uint64_t make_voxels_finite(Volume& volume) {
    if (volume.type() != VoxelType::Float32) return 0;
    const ValueRange range = volume.range();
    float* voxels = volume.data<float>();
    std::uint64_t changed = 0;
    for (std::size_t i = 0, n = volume.voxel_count(); i < n; ++i) {
        if (std::isfinite(voxels[i])) continue;
        voxels[i] = voxels[i] > 0.f ? range.max : range.min;  // NaN compares false
        ++changed;
    }
    return changed;
}

}  // namespace volvis
