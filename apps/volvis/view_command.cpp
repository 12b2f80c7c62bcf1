// `volvis view`: the interactive viewer (see viewer/viewer_app.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "viewer/viewer_options.h"
#include "volume_options.h"
#include "volvis/util/error.h"
#include "volvis/util/same_file.h"

namespace volvis::cli {

namespace {

struct ViewArguments {
    viewer::ViewerOptions options;
    VolumeOptions volume_options;
    std::string window_size = "1280x800";
};

void parse_window_size(const std::string& text, viewer::ViewerOptions& options) {
    int width = 0, height = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &extra) != 3 ||
        x != 'x' || width < 64 || height < 64 || width > 16384 || height > 16384)
        throw Error("--window-size",
                    str_cat("'", text, "' is not WxH with each from 64 to 16384"));
    options.window_width = width;
    options.window_height = height;
}

}  // namespace

void add_view_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("view", "Open the interactive viewer");
    auto a = std::make_shared<ViewArguments>();
    viewer::ViewerOptions& o = a->options;
    cmd->add_option("volume", o.volume, "Volume file or builtin:NAME[:N]")
        ->capture_default_str();
    a->volume_options.add_to(*cmd);
    cmd->add_option("--scene", o.scene_file, "Scene JSON file to start from");
    cmd->add_option("--panel", o.panel,
                    "Panel shown first: load, raycaster, tf, tf2d or clip")
        ->capture_default_str();
    cmd->add_option("--window-size", a->window_size, "Window size WxH in pixels")
        ->capture_default_str();
    cmd->add_flag("--four-up", o.four_up,
                  "Show the axial, coronal and sagittal slices beside the 3D view");
    cmd->add_option("--replay", o.replay, "Play scripted mouse input from this file");
    cmd->add_option("--frames", o.frames,
                    "Run this many frames, wait for full quality, then save and exit");
    cmd->add_option("--screenshot", o.screenshot,
                    "Save the window to this PNG at the end");
    cmd->add_option("--save-scene", o.save_scene, "Save the scene JSON at the end");
    cmd->add_option("--save-render", o.save_render,
                    "Save the full-quality rendering to this PNG at the end");
    cmd->add_flag("--log-frames", o.log_frames,
                  "Print a line per frame shown and per scripted input event");
    cmd->callback([a] {
        a->options.read_options = a->volume_options.read_options();
        parse_window_size(a->window_size, a->options);
        // What the window saves at the end never replaces what it was started from.
        const viewer::ViewerOptions& o = a->options;
        std::vector<std::string> outputs;
        for (const std::string* out : {&o.screenshot, &o.save_scene, &o.save_render})
            if (!out->empty()) outputs.push_back(*out);
        check_outputs_spare_inputs(outputs, o.inputs());
        viewer::run_viewer(a->options);
    });
}

}  // namespace volvis::cli
