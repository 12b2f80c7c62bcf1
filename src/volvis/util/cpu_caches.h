// The cache sizes that decide how the renderer lays out and reads its voxels.
#pragma once

#include <cstdint>

namespace volvis {

// The last-level cache of a current CPU (Zen 4 and 5: 32 MiB per eight cores). Voxels
// beyond it wait on memory: packets prefetch their rows, and MIP reads its volume's
// voxels directly rather than as VoxelPairs, which would double what misses.
inline constexpr std::int64_t kLastLevelCacheBytes = std::int64_t(32) << 20;

}  // namespace volvis
