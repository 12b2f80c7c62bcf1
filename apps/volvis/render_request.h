// What `volvis render` was asked, for the paths that render a volume in parts: across MPI
// ranks (distributed.h) and out of core (out_of_core_render.h).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "volvis/io/volume_io.h"
#include "volvis/scene/scene.h"

namespace volvis::cli {

// The read options and the scene (not yet resolved) are made by the path, so that under
// MPI a bad option or scene file fails on every rank alike.
struct RenderRequest {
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

}  // namespace volvis::cli
