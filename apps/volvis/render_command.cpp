// `volvis render`: a scene (from a JSON file and flags) and a volume in, a PNG out.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "distributed.h"
#include "out_of_core_render.h"
#include "scene_options.h"
#include "volume_options.h"
#include "volvis/io/png.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/scene_json.h"
#include "volvis/scene/scene_overrides.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/progress.h"
#include "volvis/util/same_file.h"
#include "volvis/volume/finite_voxels.h"

namespace volvis::cli {

namespace {

struct RenderArguments {
    std::string volume, output, scene_file, dump_scene;
    VolumeOptions volume_options;
    // Overrides of the scene, one flag per parameter of the table that has one.
    SceneOptions scene_options;
    std::optional<std::string> transfer_function;
    bool stats = false;
    int threads = 0;
};

// The files named on the command line that are read besides the volume: the scene file
// and a transfer function file.
io::FileList named_inputs(const RenderArguments& a) {
    io::FileList inputs;
    if (!a.scene_file.empty()) inputs.push_back(a.scene_file);
    if (a.transfer_function) {
        const std::vector<std::string_view> presets = transfer_function_preset_names();
        if (std::find(presets.begin(), presets.end(), *a.transfer_function) ==
                presets.end() &&
            *a.transfer_function != kAutoTransferFunction)
            inputs.push_back(*a.transfer_function);  // a file of control points
    }
    return inputs;
}

void run_render(const RenderArguments& a) {
    auto make_scene = [&a] {
        Scene scene = a.scene_file.empty() ? Scene{} : read_scene_file(a.scene_file);
        const nlohmann::json patch = a.scene_options.overrides();
        scene = scene_from_json(patch, scene);
        apply_flags_to_mode(scene, patch, a.transfer_function.has_value());
        return scene;
    };
    // Every file read, which no output may replace.
    io::FileList inputs = named_inputs(a);
    const RenderRequest request{
        .volume = a.volume,
        .read_options = [&a] { return a.volume_options.read_options(); },
        .scene = make_scene,
        .transfer_function = a.transfer_function,
        .inputs = inputs,
        .output = a.output,
        .dump_scene = a.dump_scene,
        .threads = a.threads,
        .stats = a.stats,
    };
    if (distributed_session()) return run_distributed_render(request);
    const io::ReadOptions read_options = a.volume_options.read_options();
    if (auto source = out_of_core_source(a.volume, read_options))
        return run_out_of_core_render(request, std::move(source));
    Scene scene = make_scene();
    std::unique_ptr<ProgressReporter> bar = terminal_progress_bar(stderr);
    ScopedProgressReporter reporting(bar.get());
    Volume volume = io::read_volume(a.volume, read_options, &inputs);
    make_voxels_finite(volume);
    auto shared = std::make_shared<const Volume>(std::move(volume));
    if (a.transfer_function)
        scene.transfer_function =
            resolve_transfer_function(*a.transfer_function, *shared);
    scene = resolve_scene(scene, *shared);
    std::vector<std::string> outputs = {a.output};
    if (!a.dump_scene.empty()) outputs.push_back(a.dump_scene);
    check_outputs_spare_inputs(outputs, inputs);
    if (!a.dump_scene.empty()) write_scene_file(scene, a.dump_scene);

    RenderOptions options;
    options.threads = a.threads;
    RenderStats stats;
    Image image = render(shared, scene, options, &stats);
    io::write_png(a.output, {image.width(), image.height(),
                             image.to_rgba8(scene.image.background)});
    // With the image (or the scene) on standard output, the statistics go to stderr.
    bool stdout_taken = is_standard_output(a.output) || is_standard_output(a.dump_scene);
    if (a.stats)
        std::fprintf(stdout_taken ? stderr : stdout,
                     "%dx%d %s: %llu rays, %llu samples, %.1f ms\n", image.width(),
                     image.height(), std::string(to_string(scene.mode)).c_str(),
                     static_cast<unsigned long long>(stats.rays),
                     static_cast<unsigned long long>(stats.samples), stats.milliseconds);
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "Render a volume to a PNG image");
    auto a = std::make_shared<RenderArguments>();
    cmd->add_option("volume", a->volume, "Volume file or builtin:NAME[:N]")->required();
    cmd->add_option("-o,--output", a->output,
                    "PNG file to write (- for standard output); never one of the files "
                    "read")
        ->required();
    cmd->add_option("--scene", a->scene_file,
                    "Scene JSON file; the flags below override it");
    a->scene_options.add_to(*cmd);
    cmd->add_option(
        "--tf", a->transfer_function,
        "Transfer function: a preset (tudelft, tue, ct-bone, ct-skin, grey), auto "
        "(opaque at the boundaries found in the volume) or a JSON file of control "
        "points");
    cmd->add_option("--threads", a->threads, "Render threads (0: every core)")
        ->check(CLI::Range(0, 1024));
    cmd->add_option("--dump-scene", a->dump_scene,
                    "Write the effective scene as JSON (- for standard output)");
    cmd->add_flag("--stats", a->stats, "Print rays, samples and render time");
    a->volume_options.add_to(*cmd);
    cmd->footer(str_cat("Scene file keys (--scene; every one optional):\n",
                        scene_parameter_listing()));
    cmd->callback([a] { run_render(*a); });
}

}  // namespace volvis::cli
