// Reading one brick of a volume from its raw source: only the brick's bytes, by
// offsets, so that no process of a distributed render reads or holds the whole volume.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "volvis/distributed/kd_split.h"
#include "volvis/io/raw_source.h"
#include "volvis/volume/volume.h"

namespace volvis::distributed {

// A run of bytes of one file that lands at `to` in the brick's voxels.
struct ReadRun {
    std::size_t file = 0;  // index into RawSource::files
    std::uint64_t offset = 0, bytes = 0;
    std::uint64_t to = 0;
};

// The runs that read the voxels `box` of `source`, in the brick's order (x fastest):
// one per row of the box along x, merged where consecutive rows are consecutive in the
// file (a box spanning whole rows reads planes, one spanning whole planes reads once).
std::vector<ReadRun> brick_runs(const io::RawSource& source, const VoxelBox& box);

// The voxels `box` of `source` as a volume (native byte order, range updated). Throws
// Error naming the file for one that cannot be opened or ends early, and for a brick
// beyond options.max_memory.
Volume read_brick(const io::RawSource& source, const VoxelBox& box,
                  const io::ReadOptions& options);

}  // namespace volvis::distributed
