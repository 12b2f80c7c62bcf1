// What `volvis view` was asked to do, from its command line.
#pragma once

#include <string>
#include <vector>

#include "volvis/io/volume_io.h"

namespace volvis::viewer {

struct ViewerOptions {
    std::string volume = "builtin:marschner-lobb";  // a file or builtin:NAME[:N]
    io::ReadOptions read_options;
    std::string scene_file;  // a scene JSON to start from
    std::string panel = "raycaster";
    int window_width = 1280, window_height = 800;
    bool four_up = false;  // the three slice views beside the 3D view

    // Scripted runs: play `replay`, run at least `frames` frames, wait for full
    // refinement, then write what was asked for and exit.
    std::string replay;
    int frames = 0;
    std::string screenshot;   // the window, panels included (PNG)
    std::string save_scene;   // the scene as `volvis render --scene` reads it
    std::string save_render;  // the full-quality image of the scene (PNG)
    bool log_frames = false;  // one line per frame shown and per input event, on stdout

    bool scripted() const { return frames > 0 || !replay.empty(); }
    // The files the viewer starts from (volume, scene, script), which nothing it writes
    // may replace.
    std::vector<std::string> inputs() const {
        std::vector<std::string> files;
        for (const std::string* in : {&volume, &scene_file, &replay})
            if (!in->empty()) files.push_back(*in);
        return files;
    }
};

// Opens the window and runs until it is closed (or the script ends). Throws Error, e.g.
// when no display can be opened.
void run_viewer(const ViewerOptions& options);

}  // namespace volvis::viewer
