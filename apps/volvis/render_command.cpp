// `volvis render`: a scene (from a JSON file and flags) and a volume in, a PNG out.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "scene_options.h"
#include "volume_options.h"
#include "volvis/io/png.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/scene_json.h"
#include "volvis/scene/scene_overrides.h"
#include "volvis/util/error.h"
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

void run_render(const RenderArguments& a) {
    Scene scene = a.scene_file.empty() ? Scene{} : read_scene_file(a.scene_file);
    scene = scene_from_json(a.scene_options.overrides(), scene);
    Volume volume = io::read_volume(a.volume, a.volume_options.read_options());
    make_voxels_finite(volume);
    auto shared = std::make_shared<const Volume>(std::move(volume));
    if (a.transfer_function)
        scene.transfer_function =
            resolve_transfer_function(*a.transfer_function, *shared);
    scene = resolve_scene(scene, *shared);
    if (!a.dump_scene.empty()) write_scene_file(scene, a.dump_scene);

    RenderOptions options;
    options.threads = a.threads;
    RenderStats stats;
    Image image = render(shared, scene, options, &stats);
    io::write_png(a.output, {image.width(), image.height(),
                             image.to_rgba8(scene.image.background)});
    if (a.stats)
        std::printf("%dx%d %s: %llu rays, %llu samples, %.1f ms\n", image.width(),
                    image.height(), std::string(to_string(scene.mode)).c_str(),
                    static_cast<unsigned long long>(stats.rays),
                    static_cast<unsigned long long>(stats.samples), stats.milliseconds);
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "Render a volume to a PNG image");
    auto a = std::make_shared<RenderArguments>();
    cmd->add_option("volume", a->volume, "Volume file or builtin:NAME[:N]")->required();
    cmd->add_option("-o,--output", a->output, "PNG file to write")->required();
    cmd->add_option("--scene", a->scene_file,
                    "Scene JSON file; the flags below override it");
    a->scene_options.add_to(*cmd);
    cmd->add_option(
        "--tf", a->transfer_function,
        "Transfer function: a preset (tudelft, tue, ct-bone, ct-skin, grey) or a "
        "JSON file of control points");
    cmd->add_option("--threads", a->threads, "Render threads (0: every core)")
        ->check(CLI::Range(0, 1024));
    cmd->add_option("--dump-scene", a->dump_scene, "Write the effective scene as JSON");
    cmd->add_flag("--stats", a->stats, "Print rays, samples and render time");
    a->volume_options.add_to(*cmd);
    cmd->footer(str_cat("Scene file keys (--scene; every one optional):\n",
                        scene_parameter_listing()));
    cmd->callback([a] { run_render(*a); });
}

}  // namespace volvis::cli
