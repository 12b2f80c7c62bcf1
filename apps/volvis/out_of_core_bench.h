// `volvis bench --out-of-core FILE`: the frames of a volume stored raw or in a Zarr store
// rendered part by part within --max-memory (distributed::OutOfCoreVolume), cold and warm,
// against the same volume in memory.
#pragma once

#include <string>

#include "volvis/io/volume_io.h"

namespace volvis::cli {

struct OutOfCoreBenchRequest {
    std::string path;
    io::ReadOptions read_options;  // max_memory: the out-of-core budget
    int directions = 4;            // views per mode, the camera turning about the volume
    int threads = 0;               // render threads (0: every core)
    bool in_memory = true;         // also render the volume read whole
    std::string json;              // where to write every frame's figures ("": nowhere)
};

// For compositing and MIP, per direction: a cold frame (the part cache emptied and the
// volume's files dropped from the page cache), then a warm one of the same view (the
// parts the budget kept, the rest from the page cache); then, with `in_memory`, the
// same views of the whole volume in memory. Prints per mode and kind the median frame
// time, ms per Gvoxel, the ratio to the in-memory frame, bytes read and parts loaded
// per frame, and whether the images are the in-memory ones.
void run_out_of_core_bench(const OutOfCoreBenchRequest& request);

}  // namespace volvis::cli
