// The distributed paths of `volvis render` and `volvis bench --mpi`, for builds with
// VOLVIS_MPI: under mpirun (or srun) every rank runs the command, renders its brick of
// the volume and takes part in compositing; rank 0 writes the image and the report.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "volvis/io/volume_io.h"
#include "volvis/scene/scene.h"

namespace volvis::cli {

// Whether this process is one rank of an MPI job (always false without VOLVIS_MPI).
bool distributed_session();

// What `volvis render` was asked; the read options and the scene (not yet resolved)
// are made by every rank, so that a bad option or scene file fails on all alike.
struct DistributedRender {
    std::string volume;
    std::function<io::ReadOptions()> read_options;
    std::function<Scene()> scene;
    std::optional<std::string> transfer_function;
    io::FileList
        inputs;  // the files read besides the volume, which no output may replace
    std::string output, dump_scene;
    int threads = 0;
    bool stats = false;
};
void run_distributed_render(const DistributedRender& r);

struct DistributedBench {
    std::string volume, datasets, scene_file, filter, json;
    int frames = 0;
    int threads = 0;
    bool quick = false, list = false;
    bool in_turn = false;  // the ranks render one after another (DistributedVolume)
};
void run_distributed_bench(const DistributedBench& b);

}  // namespace volvis::cli
