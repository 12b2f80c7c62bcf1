// `volvis render`: a scene (from a JSON file and flags) and a volume in, a PNG out.
#include <charconv>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "distributed.h"
#include "volume_options.h"
#include "volvis/io/png.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"
#include "volvis/volume/finite_voxels.h"

namespace volvis::cli {

namespace {

struct RenderArguments {
    std::string volume, output, scene_file, dump_scene;
    VolumeOptions volume_options;
    // Overrides of the scene: each set flag becomes one entry of a JSON patch, so that the
    // flags are validated by exactly the rules that apply to scene files.
    std::optional<std::string> mode, interpolation, size, projection, transfer_function,
        shading, iso_color;
    std::optional<float> azimuth, elevation, roll, zoom, field_of_view, step, iso,
        early_termination;
    bool boundary = false, silhouette = false, jitter = false, stats = false;
    int threads = 0;
};

std::vector<float> parse_numbers(std::string_view option, std::string_view text,
                                 char separator, std::size_t count) {
    std::vector<float> numbers;
    while (true) {
        std::size_t end = text.find(separator);
        std::string_view item = text.substr(0, end);
        float value = 0.f;
        auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (ec != std::errc() || ptr != item.data() + item.size() || item.empty())
            throw Error(option, str_cat("'", text, "' is not ", count,
                                        " numbers separated by '", separator, "'"));
        numbers.push_back(value);
        if (end == std::string_view::npos) break;
        text.remove_prefix(end + 1);
    }
    if (numbers.size() != count)
        throw Error(option,
                    str_cat("expected ", count, " numbers, got ", numbers.size()));
    return numbers;
}

nlohmann::json scene_overrides(const RenderArguments& a) {
    nlohmann::json patch = nlohmann::json::object();
    if (a.mode) patch["mode"] = *a.mode;
    if (a.interpolation) patch["sampling"]["interpolation"] = *a.interpolation;
    if (a.step) patch["sampling"]["step"] = *a.step;
    if (a.jitter) patch["sampling"]["jitter"] = true;
    if (a.early_termination)
        patch["sampling"]["early_termination"] = *a.early_termination;
    if (a.projection) patch["view"]["projection"] = *a.projection;
    if (a.azimuth) patch["view"]["azimuth"] = *a.azimuth;
    if (a.elevation) patch["view"]["elevation"] = *a.elevation;
    if (a.roll) patch["view"]["roll"] = *a.roll;
    if (a.zoom) patch["view"]["zoom"] = *a.zoom;
    if (a.field_of_view) patch["view"]["field_of_view"] = *a.field_of_view;
    if (a.iso) patch["iso"]["value"] = *a.iso;
    if (a.iso_color)
        patch["iso"]["color"] = parse_numbers("--iso-color", *a.iso_color, ',', 3);
    if (a.shading) patch["shading"]["model"] = *a.shading;
    if (a.boundary) patch["shading"]["boundary"]["enabled"] = true;
    if (a.silhouette) patch["shading"]["silhouette"]["enabled"] = true;
    if (a.size) {
        bool square = a.size->find('x') == std::string::npos;
        std::vector<float> wh = square ? parse_numbers("--size", *a.size, 'x', 1)
                                       : parse_numbers("--size", *a.size, 'x', 2);
        for (float v : wh)
            if (v != std::floor(v))
                throw Error("--size", str_cat("'", *a.size, "' is not whole pixels"));
        patch["image"]["width"] = int(wh[0]);
        patch["image"]["height"] = int(wh[square ? 0 : 1]);
    }
    return patch;
}

void run_render(const RenderArguments& a) {
    auto make_scene = [&a] {
        Scene scene = a.scene_file.empty() ? Scene{} : read_scene_file(a.scene_file);
        return scene_from_json(scene_overrides(a), scene);
    };
    if (distributed_session())
        return run_distributed_render(
            {a.volume, [&a] { return a.volume_options.read_options(); }, make_scene,
             a.transfer_function, a.output, a.dump_scene, a.threads, a.stats});
    Scene scene = make_scene();
    Volume volume = io::read_volume(a.volume, a.volume_options.read_options());
    make_voxels_finite(volume);
    auto shared = std::make_shared<const Volume>(std::move(volume));
    if (a.transfer_function)
        scene.transfer_function =
            resolve_transfer_function(*a.transfer_function, shared->range());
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

// --tf names a preset (laid over the volume's range) or a JSON file of control points.
TransferFunction1D resolve_transfer_function(const std::string& name, ValueRange range) {
    for (std::string_view preset : transfer_function_preset_names())
        if (name == preset) return transfer_function_preset(name, range);
    return read_transfer_function_file(name);
}

void add_render_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "Render a volume to a PNG image");
    auto a = std::make_shared<RenderArguments>();
    cmd->add_option("volume", a->volume, "Volume file or builtin:NAME[:N]")->required();
    cmd->add_option("-o,--output", a->output, "PNG file to write")->required();
    cmd->add_option("--scene", a->scene_file,
                    "Scene JSON file; the flags below override it");
    cmd->add_option("--mode", a->mode, "slicer, mip, composite, iso or tf2d");
    cmd->add_option("--interp", a->interpolation, "nearest, linear or cubic");
    cmd->add_option("--size", a->size, "Image size: N (square) or WxH");
    cmd->add_option("--azimuth", a->azimuth, "Degrees about the volume's z axis");
    cmd->add_option("--elevation", a->elevation, "Degrees above the xy plane");
    cmd->add_option("--roll", a->roll, "Degrees about the view direction");
    cmd->add_option("--zoom", a->zoom, "Magnification (1 fits the volume's diagonal)");
    cmd->add_option("--projection", a->projection, "orthographic or perspective");
    cmd->add_option("--fov", a->field_of_view,
                    "Vertical field of view in degrees (perspective)");
    cmd->add_option("--step", a->step,
                    "Sample distance in voxels (1: one sample per voxel)");
    cmd->add_flag("--jitter", a->jitter,
                  "Jitter ray starts per pixel against wood-grain banding");
    cmd->add_option("--early-termination", a->early_termination,
                    "Stop rays at this opacity (default 0.95)");
    cmd->add_option("--iso", a->iso, "Iso value (default: middle of the value range)");
    cmd->add_option("--iso-color", a->iso_color, "Iso surface colour as r,g,b in [0, 1]");
    cmd->add_option(
        "--tf", a->transfer_function,
        "Transfer function: a preset (tudelft, tue, ct-bone, ct-skin, grey) or a "
        "JSON file of control points");
    cmd->add_option("--shading", a->shading, "phong, gooch or none");
    cmd->add_flag("--boundary", a->boundary, "Boundary enhancement (Rheingans & Ebert)");
    cmd->add_flag("--silhouette", a->silhouette,
                  "Silhouette enhancement (Rheingans & Ebert)");
    cmd->add_option("--threads", a->threads, "Render threads (0: every core)")
        ->check(CLI::Range(0, 1024));
    cmd->add_option("--dump-scene", a->dump_scene, "Write the effective scene as JSON");
    cmd->add_flag("--stats", a->stats, "Print rays, samples and render time");
    a->volume_options.add_to(*cmd);
    cmd->callback([a] { run_render(*a); });
}

}  // namespace volvis::cli
