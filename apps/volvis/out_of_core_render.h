// The out-of-core path of `volvis render`: a volume whose voxels exceed --max-memory,
// stored raw (raw files and slice stacks, .fld, NRRD and MetaImage with raw encoding,
// .dat), rendered part by part within that budget (distributed::OutOfCoreVolume).
#pragma once

#include <optional>

#include "render_request.h"
#include "volvis/io/raw_source.h"

namespace volvis::cli {

// The raw source of `path` where its voxels exceed options.max_memory and it can be read
// by parts; none where it is read whole (and refused if too large, as read_volume does).
std::optional<io::RawSource> out_of_core_source(const std::string& path,
                                                const io::ReadOptions& options);

void run_out_of_core_render(const RenderRequest& r, io::RawSource source);

}  // namespace volvis::cli
