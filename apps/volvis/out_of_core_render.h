// The out-of-core path of `volvis render`: a volume whose voxels exceed --max-memory,
// stored raw (raw files and slice stacks, .fld, NRRD and MetaImage with raw encoding,
// .dat) or in a Zarr store, rendered part by part within that budget
// (distributed::OutOfCoreVolume).
#pragma once

#include <memory>
#include <string>

#include "render_request.h"
#include "volvis/distributed/brick_source.h"

namespace volvis::cli {

// The source of the parts of `path` where it is stored raw or is a Zarr store; null
// where it must be read whole.
std::unique_ptr<const distributed::BrickSource> brick_source(
    const std::string& path, const io::ReadOptions& options);

// The source of the parts of `path` where its voxels exceed options.max_memory and it
// can be read by parts; null where it is read whole (and refused if too large, as
// read_volume() does).
std::unique_ptr<const distributed::BrickSource> out_of_core_source(
    const std::string& path, const io::ReadOptions& options);

void run_out_of_core_render(const RenderRequest& r,
                            std::unique_ptr<const distributed::BrickSource> source);

}  // namespace volvis::cli
