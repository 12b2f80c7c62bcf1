// `volvis bench`: renders a fixed suite of scenes and reports the median time per frame,
// rays/s and samples/s, optionally as JSON. Each case renders two untimed frames first,
// then several timed frames while the camera turns about the volume. The first derives
// the gradients, the min/max grid and the bricks' classification, which a viewer pays
// once per volume or transfer function; the second makes the cell codes. Both images are
// fresh memory, whose pages the tracing threads fault in, a noticeable part of a short
// frame; from the third on glibc reuses it.
//
// With --volume and --scene it renders those scenes instead, one after another on the one
// loaded volume, each with its own view in every frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "distributed.h"
#include "out_of_core_bench.h"
#include "volume_options.h"
#include "volvis/io/png.h"
#include "volvis/io/volume_io.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/scene_json.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/same_file.h"
#include "volvis/util/thread_pool.h"
#include "volvis/volume/ct_phantom.h"
#include "volvis/volume/finite_voxels.h"

namespace volvis::cli {

namespace {

struct BenchArguments {
    std::string filter, json, datasets = "../shared/datasets", volume;
    // With --volume: the scenes to time, and where to save each one's last frame (none, or
    // one file per scene).
    std::vector<std::string> scene_files, saves;
    bool quick = false, large = false, huge = false, list = false, mpi = false,
         in_turn = false;
    // --out-of-core FILE: that volume rendered in parts (out_of_core_bench.h), read with
    // `volume_options` (--max-memory: the budget).
    std::string out_of_core;
    VolumeOptions volume_options;
    bool no_in_memory = false;
    int frames = 0;
    // Render threads (0: every core); with more than one count each case renders its
    // frames with each count in turn.
    std::vector<int> threads{0};
};

// A volume of the suite: how to load it (adding the files it reads to the list), and the
// settings that suit its values.
struct BenchVolume {
    std::string name;
    std::function<Volume(const BenchArguments&, io::FileList*)> load;
    // Composite transfer function and iso value; empty / unset: the renderer's defaults.
    TransferFunction1D transfer_function;
    std::optional<float> iso;
};

Volume read_builtin(const std::string& spec) { return io::read_volume(spec); }

// The CT head: 113 big-endian int16 slices of 256^2, voxels 1:1:2.
Volume read_ct_head(const BenchArguments& a, io::FileList* files) {
    io::ReadOptions options;
    options.slice_stack = true;
    options.raw = io::RawLayout{
        {256, 256, 0}, VoxelType::Int16, io::ByteOrder::Big, 0, {1.f, 1.f, 2.f}};
    return io::read_volume(a.datasets + "/CThead/CThead", options, files);
}

std::vector<BenchVolume> bench_volumes() {
    auto builtin = [](std::string spec) {
        return
            [spec](const BenchArguments&, io::FileList*) { return read_builtin(spec); };
    };
    auto ct_like_u8 = [](int n) {
        return
            [n](const BenchArguments&, io::FileList*) { return make_ct_like(n, false); };
    };
    return {
        {"marschner-lobb-41", builtin("builtin:marschner-lobb:41"), {}, {}},
        {"shepp-logan-128", builtin("builtin:shepp-logan:128"), {}, {}},
        {"ct-like-128", builtin("builtin:ct-like:128"),
         ct_transfer_function(50.f, 150.f, 255.f), 150.f},
        {"ct-like-256", builtin("builtin:ct-like:256"),
         ct_transfer_function(50.f, 150.f, 255.f), 150.f},
        {"ct-like-384", builtin("builtin:ct-like:384"),
         ct_transfer_function(800.f, 2400.f, 4095.f), 2400.f},
        {"ct-like-512", builtin("builtin:ct-like:512"),
         ct_transfer_function(800.f, 2400.f, 4095.f), 2400.f},
        {"ct-like-1024", builtin("builtin:ct-like:1024"),
         ct_transfer_function(800.f, 2400.f, 4095.f), 2400.f},
        {"ct-like-2048", builtin("builtin:ct-like:2048"),
         ct_transfer_function(800.f, 2400.f, 4095.f), 2400.f},
        // The large sizes with uint8 voxels, for the cost per sample of each voxel type.
        {"ct-like-512-u8", ct_like_u8(512), ct_transfer_function(50.f, 150.f, 255.f),
         150.f},
        {"ct-like-1024-u8", ct_like_u8(1024), ct_transfer_function(50.f, 150.f, 255.f),
         150.f},
        {"ct-like-2048-u8", ct_like_u8(2048), ct_transfer_function(50.f, 150.f, 255.f),
         150.f},
        {"cthead", read_ct_head, ct_transfer_function(500.f, 1150.f, 3272.f), 1150.f},
    };
}

struct BenchCase {
    // mode: a render mode, or composite-phong, or composite-shadows and composite-ao (Phong
    // with shadows, with ambient occlusion at strength 1)
    std::string volume, mode;
    Interpolation interpolation = Interpolation::Linear;
    int size = 512;
    std::string name() const {
        return str_cat(volume, "/", mode, "/", to_string(interpolation), "/", size);
    }
};

// Every mode on every volume at 512^2; shadows, ambient occlusion and pre-integrated
// compositing on the CT-like 256^3 volume and the CT head; the filters on the CT-like volumes; the image
// sizes and the volume sizes on the 256^3 CT-like volume; with `large`, the cost per
// sample against the volume's size: the CT-like volumes of 512^3 and 1024^3 (2 GiB),
// uint16 and uint8, in the modes whose cost per sample must not grow with the volume;
// with `huge` the same of 2048^3 (16 and 8 GiB).
std::vector<BenchCase> bench_suite(bool quick, bool large, bool huge) {
    const std::vector<std::string> modes = {
        "slicer", "mip", "composite", "composite-phong", "iso", "tf2d", "pathtrace"};
    std::vector<BenchCase> suite;
    auto add = [&suite](BenchCase c) {
        for (const BenchCase& s : suite)
            if (s.name() == c.name()) return;
        suite.push_back(std::move(c));
    };
    for (std::string volume : {"marschner-lobb-41", "shepp-logan-128", "ct-like-256",
                               "ct-like-512", "cthead"}) {
        if (quick && volume == "ct-like-512") continue;
        for (const std::string& mode : modes) add({volume, mode});
    }
    for (std::string volume : {"ct-like-256", "cthead"})
        for (std::string mode :
             {"composite-shadows", "composite-ao", "composite-preintegrated",
              "composite-phong-preintegrated"})
            add({volume, mode});
    for (std::string volume : {"ct-like-256", "cthead"})
        for (std::string mode : {"mip", "composite", "composite-phong", "iso"})
            for (Interpolation i : {Interpolation::Nearest, Interpolation::Cubic})
                add({volume, mode, i});
    for (int size : {256, 1024})
        if (!(quick && size == 1024))
            for (std::string mode : {"composite", "composite-phong"})
                add({"ct-like-256", mode, Interpolation::Linear, size});
    for (std::string volume : {"ct-like-128", "ct-like-384", "ct-like-512"})
        if (!quick || volume == "ct-like-128") add({volume, "composite"});
    // Each at 512^2, the same view whatever the size, and at (n / 2)^2, where the rays lie
    // as many voxels apart at every size (3.5: the image spans the volume's diagonal):
    // the first compares the volumes as a viewer shows them, the second the volume's
    // size alone.
    auto add_per_sample = [&add](int n) {
        for (std::string volume : {str_cat("ct-like-", n), str_cat("ct-like-", n, "-u8")})
            for (std::string mode : {"mip", "composite", "composite-phong"})
                for (int size : {512, n / 2})
                    add({volume, mode, Interpolation::Linear, size});
    };
    if (large) {
        add_per_sample(512);
        add_per_sample(1024);
        add({"ct-like-1024", "iso"});
    }
    if (huge) add_per_sample(2048);
    // Cases sharing a volume run together, so each volume is loaded once.
    std::stable_sort(
        suite.begin(), suite.end(),
        [](const BenchCase& a, const BenchCase& b) { return a.volume < b.volume; });
    return suite;
}

// A mode ending in "-preintegrated" composites pre-integrated segments, to weigh what
// pre-integration costs.
Scene case_scene(const BenchCase& c, const BenchVolume& v) {
    constexpr std::string_view kPreintegrated = "-preintegrated";
    const bool preintegrated = c.mode.ends_with(kPreintegrated);
    const std::string mode =
        preintegrated ? c.mode.substr(0, c.mode.size() - kPreintegrated.size()) : c.mode;
    Scene scene;
    scene.mode = parse_render_mode(mode.starts_with("composite-") ? "composite" : mode);
    scene.sampling.preintegration = preintegrated;
    scene.sampling.interpolation = c.interpolation;
    scene.shading.model = mode == "composite" ? ShadingModel::None : ShadingModel::Phong;
    scene.shading.shadows.enabled = mode == "composite-shadows";
    if (mode == "composite-ao") scene.shading.ambient_occlusion.strength = 1.f;
    scene.image.width = scene.image.height = c.size;
    scene.view.elevation = 20.f;
    if (!v.transfer_function.empty()) scene.transfer_function = v.transfer_function;
    scene.iso.value = v.iso;
    // Path tracing: a frame of one sample per pixel, what each of the viewer's frames
    // adds.
    scene.pathtrace.samples = 1;
    return scene;
}

struct Timing {
    std::vector<double> milliseconds;
    std::vector<std::uint64_t> frame_samples;  // per timed frame, as milliseconds
    std::uint64_t rays = 0, samples = 0;       // summed over the timed frames
    double median() const {
        std::vector<double> sorted = milliseconds;
        std::sort(sorted.begin(), sorted.end());
        std::size_t n = sorted.size();
        return n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    }
};

// Per set of options, two untimed frames (above), then `frames` timed ones; `turn` says
// whether the camera orbits. With several sets each view is rendered with every set in
// turn, the order reversed from one view to the next (A B B A ...), so that the sets
// share the machine's changes of speed, which on a shared machine are larger than the
// differences being measured.
std::vector<Timing> time_scene(FrameCache& frames_of, Scene scene, int frames, bool turn,
                               const std::vector<RenderOptions>& options, Image* last) {
    const int sets = int(options.size());
    std::vector<Timing> timings(options.size());
    for (int warm_up = 0; warm_up < 2; ++warm_up)
        for (const RenderOptions& o : options) frames_of.render(scene, o);
    const float azimuth = scene.view.azimuth;
    for (int i = 0; i < frames; ++i) {
        if (turn) scene.view.azimuth = azimuth + 360.f * float(i) / float(frames) + 15.f;
        for (int k = 0; k < sets; ++k) {
            const int set = i % 2 ? sets - 1 - k : k;
            Timing& timing = timings[std::size_t(set)];
            RenderStats stats;
            auto start = std::chrono::steady_clock::now();
            Image image = frames_of.render(scene, options[std::size_t(set)], &stats);
            timing.milliseconds.push_back(std::chrono::duration<double, std::milli>(
                                              std::chrono::steady_clock::now() - start)
                                              .count());
            timing.rays += stats.rays;
            timing.samples += stats.samples;
            timing.frame_samples.push_back(stats.samples);
            if (last && i == frames - 1 && set == 0) *last = std::move(image);
        }
    }
    return timings;
}

// Prints the line of the table to `table` (stdout, or stderr when the JSON goes there).
nlohmann::json report(std::FILE* table, const std::string& name, const Timing& t,
                      int frames) {
    double ms = t.median(), per_second = 1000.0 / ms;
    double rays = double(t.rays) / frames, samples = double(t.samples) / frames;
    std::fprintf(table, "%-44s %9.2f ms  %8.2f Mrays/s  %9.1f Msamples/s\n", name.c_str(),
                 ms, rays * per_second * 1e-6, samples * per_second * 1e-6);
    std::fflush(table);
    return {{"name", name},
            {"median_ms", ms},
            {"frames_ms", t.milliseconds},
            {"frames_samples", t.frame_samples},
            {"rays_per_frame", rays},
            {"samples_per_frame", samples},
            {"rays_per_second", rays * per_second},
            {"samples_per_second", samples * per_second}};
}

void run_bench(const BenchArguments& a) {
    const int frames = a.frames > 0 ? a.frames : (a.quick ? 3 : 7);
    // The files read, which --json and --save must not replace, and those two outputs.
    io::FileList inputs;
    std::vector<std::string> outputs = a.saves;
    if (!a.json.empty()) outputs.push_back(a.json);
    std::FILE* table = is_standard_output(a.json) ? stderr : stdout;
    std::vector<RenderOptions> options(a.threads.size());
    for (std::size_t i = 0; i < options.size(); ++i) options[i].threads = a.threads[i];
    // With several thread counts, each result's name ends in /threads-N.
    auto name_for = [&a](const std::string& name, std::size_t set) {
        return a.threads.size() == 1 ? name : str_cat(name, "/threads-", a.threads[set]);
    };
    auto report_all = [&](const std::string& name, const std::vector<Timing>& timings,
                          nlohmann::json& results) {
        for (std::size_t i = 0; i < timings.size(); ++i)
            results.push_back(report(table, name_for(name, i), timings[i], frames));
    };
    const std::vector<BenchVolume> volumes = bench_volumes();
    auto find_volume = [&volumes](const std::string& name) -> const BenchVolume* {
        for (const BenchVolume& v : volumes)
            if (v.name == name) return &v;
        return nullptr;
    };
    nlohmann::json results = nlohmann::json::array();

    if (!a.scene_files.empty()) {
        // The given scenes on one volume (a suite name, a builtin or a file), fixed views.
        const BenchVolume* known = find_volume(a.volume);
        Volume volume =
            known ? known->load(a, &inputs) : io::read_volume(a.volume, {}, &inputs);
        make_voxels_finite(volume);
        FrameCache frames_of(std::make_shared<const Volume>(std::move(volume)));
        std::vector<Scene> scenes;
        for (const std::string& file : a.scene_files) {
            scenes.push_back(resolve_scene(read_scene_file(file), frames_of.volume()));
            inputs.push_back(file);
        }
        check_outputs_spare_inputs(outputs, inputs);  // before the frames are timed
        for (std::size_t i = 0; i < scenes.size(); ++i) {
            Image image;
            report_all(a.volume + "/" + a.scene_files[i],
                       time_scene(frames_of, scenes[i], frames, false, options, &image),
                       results);
            if (!a.saves.empty())
                io::write_png(a.saves[i], {image.width(), image.height(),
                                           image.to_rgba8(scenes[i].image.background)});
        }
    } else {
        std::optional<std::regex> filter;
        if (!a.filter.empty()) filter.emplace(a.filter);
        std::unique_ptr<FrameCache> frames_of;
        std::string loaded, failed;
        for (const BenchCase& c : bench_suite(a.quick, a.large, a.huge)) {
            std::string name = c.name();
            if (filter && !std::regex_search(name, *filter)) continue;
            if (a.list) {
                std::fprintf(table, "%s\n", name.c_str());
                continue;
            }
            if (c.volume == failed) continue;
            const BenchVolume& v = *find_volume(c.volume);
            if (c.volume != loaded) {
                frames_of.reset();
                try {
                    frames_of = std::make_unique<FrameCache>(
                        std::make_shared<const Volume>(v.load(a, &inputs)));
                } catch (const std::exception& e) {
                    std::fprintf(table, "%-44s skipped: %s\n", (c.volume + "/*").c_str(),
                                 e.what());
                    failed = c.volume;
                    continue;
                }
                loaded = c.volume;
            }
            report_all(
                name,
                time_scene(*frames_of, case_scene(c, v), frames, true, options, nullptr),
                results);
        }
        check_outputs_spare_inputs(outputs,
                                   inputs);  // the volumes load as the suite runs
    }
    if (!a.json.empty()) {
        std::vector<int> threads;
        for (int t : a.threads) threads.push_back(t > 0 ? t : default_thread_count());
        nlohmann::json out = {{"threads", threads.size() == 1 ? nlohmann::json(threads[0])
                                                              : nlohmann::json(threads)},
                              {"frames", frames},
                              {"compiler", __VERSION__},
                              {"results", results}};
        AtomicFile file(a.json);
        file.stream() << out.dump(2) << "\n";
        file.commit();
    }
}

}  // namespace

void add_bench_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Time a fixed suite of scenes");
    auto a = std::make_shared<BenchArguments>();
    cmd->add_option("--filter", a->filter,
                    "Only the cases whose name (volume/mode/filter/size) matches this "
                    "regular expression");
    cmd->add_flag("--quick", a->quick, "Fewer frames, no 1024^2 and no 512^3 cases");
    cmd->add_flag("--large", a->large,
                  "Also the CT-like volumes of 512^3 and 1024^3 (2 GiB), 16- and 8-bit, "
                  "at 512^2 and (n/2)^2");
    cmd->add_flag(
        "--huge", a->huge,
        "Also the CT-like volumes of 2048^3 (16 and 8 GiB), at 512^2 and 1024^2");
    cmd->add_flag("--list", a->list, "List the cases instead of running them");
    cmd->add_option("--frames", a->frames, "Timed frames per case (default 7, quick 3)")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--threads", a->threads,
                    "Render threads (0: every core); a list such as 1,2 renders each "
                    "view with each count in turn and reports each")
        ->delimiter(',')
        ->check(CLI::Range(0, 1024));
    cmd->add_option("--json", a->json,
                    "Write the results as JSON to this file (- for standard output, the "
                    "table then going to stderr)");
    cmd->add_option("--datasets", a->datasets,
                    "Folder of the shared datasets (holds CThead/)");
    cmd->add_option("--volume", a->volume,
                    "With --scene: a suite volume name (ct-like-256, cthead, ...), a "
                    "builtin:NAME[:N] or a volume file");
    cmd->add_option(
        "--scene", a->scene_files,
        "Time these scene files on --volume, one after another, each with its "
        "own view in every frame");
    cmd->add_option("--save", a->saves,
                    "With --scene: write each scene's last frame as PNG, one file per "
                    "scene (- for standard output)");
    cmd->add_flag("--mpi", a->mpi,
                  "Distributed: run under mpirun, time each frame's render per rank, "
                  "compositing and bytes sent (on ct-like-256 unless --volume says)");
    cmd->add_flag("--ranks-in-turn", a->in_turn,
                  "With --mpi: the ranks render one after another, each timed alone (for "
                  "machines with fewer cores than ranks)");
    cmd->add_option("--out-of-core", a->out_of_core,
                    "Time this volume (stored raw or a Zarr store) rendered in parts "
                    "within --max-memory: cold and warm frames of compositing and MIP "
                    "against the volume in memory, --frames directions (default 4)");
    cmd->add_flag("--no-in-memory", a->no_in_memory,
                  "With --out-of-core: leave out the frames of the volume in memory");
    a->volume_options.add_to(*cmd);
    cmd->callback([a] {
        if (!a->out_of_core.empty())
            return run_out_of_core_bench({a->out_of_core,
                                          a->volume_options.read_options(),
                                          a->frames > 0 ? a->frames : 4,
                                          a->threads.front(), !a->no_in_memory, a->json});
        if (a->mpi) {
            if (a->scene_files.size() > 1)
                throw Error("bench", "--mpi times one --scene at a time");
            return run_distributed_bench(
                {a->volume, a->datasets,
                 a->scene_files.empty() ? std::string() : a->scene_files.front(),
                 a->filter, a->json, a->frames, a->threads.front(), a->quick, a->list,
                 a->in_turn});
        }
        if (a->scene_files.empty() != a->volume.empty())
            throw Error("bench", "--scene and --volume go together");
        if (!a->saves.empty() && a->saves.size() != a->scene_files.size())
            throw Error("bench", "--save needs one file per --scene");
        run_bench(*a);
    });
}

}  // namespace volvis::cli
