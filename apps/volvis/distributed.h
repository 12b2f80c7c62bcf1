// The distributed paths of `volvis render` and `volvis bench --mpi`, for builds with
// VOLVIS_MPI: under mpirun (or srun) every rank runs the command, renders its brick of
// the volume and takes part in compositing; rank 0 writes the image and the report.
#pragma once

#include <string>

#include "render_request.h"

namespace volvis::cli {

// Whether this process is one rank of an MPI job (always false without VOLVIS_MPI).
bool distributed_session();

void run_distributed_render(const RenderRequest& r);

struct DistributedBench {
    std::string volume, datasets, scene_file, filter, json;
    int frames = 0;
    int threads = 0;
    bool quick = false, list = false;
    bool in_turn = false;  // the ranks render one after another (DistributedVolume)
};
void run_distributed_bench(const DistributedBench& b);

}  // namespace volvis::cli
