#include "distributed.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>

#include "volvis/io/png.h"
#include "volvis/scene/scene_json.h"
#include "volvis/scene/scene_overrides.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/same_file.h"

#ifdef VOLVIS_MPI
#include "volvis/distributed/mpi/distributed_volume.h"
#include "volvis/distributed/mpi/mpi_session.h"
#include "volvis/distributed/part.h"
#endif

namespace volvis::cli {

#ifndef VOLVIS_MPI

bool distributed_session() { return false; }

void run_distributed_render(const RenderRequest&) {
    throw Error("render", "this volvis was built without MPI (-DVOLVIS_MPI=ON)");
}

void run_distributed_bench(const DistributedBench&) {
    throw Error("bench", "--mpi needs a volvis built with MPI (-DVOLVIS_MPI=ON)");
}

#else

using distributed::collectively;
using distributed::DistributedVolume;
using distributed::FrameStats;

bool distributed_session() { return distributed::MpiSession::active(); }

namespace {

bool is_rank_0() { return distributed::world_rank() == 0; }

}  // namespace

void run_distributed_render(const RenderRequest& r) {
    const bool rank_0 = is_rank_0();
    io::ReadOptions read_options;
    Scene scene;
    collectively([&] {
        read_options = r.read_options();
        scene = r.scene();
    });
    DistributedVolume volume(r.volume, read_options, distributed::ghost_voxels(scene));
    collectively([&] {
        if (r.transfer_function)
            scene.transfer_function =
                resolve_transfer_function(*r.transfer_function, volume.range());
        scene = volume.resolve(scene);
        if (!rank_0) return;
        std::vector<std::string> outputs = {r.output};
        if (!r.dump_scene.empty()) outputs.push_back(r.dump_scene);
        io::FileList inputs = r.inputs;
        inputs.insert(inputs.end(), volume.files_read().begin(),
                      volume.files_read().end());
        check_outputs_spare_inputs(outputs, inputs);
        if (!r.dump_scene.empty()) write_scene_file(scene, r.dump_scene);
    });
    RenderOptions options;
    options.threads = r.threads;
    FrameStats stats;
    std::vector<std::uint8_t> pixels = volume.render_rgba8(scene, options, &stats);
    // Only a whole image is written, and only once every rank has rendered its part.
    collectively([&] {
        if (rank_0)
            io::write_png(r.output,
                          {scene.image.width, scene.image.height, std::move(pixels)});
    });
    // With the image (or the scene) on standard output, the statistics go to stderr.
    const bool stdout_taken =
        is_standard_output(r.output) || is_standard_output(r.dump_scene);
    if (r.stats && rank_0)
        std::fprintf(stdout_taken ? stderr : stdout,
                     "%dx%d %s: %d ranks, %llu samples, render %.1f .. %.1f ms per rank, "
                     "composite %.1f ms, %.2f MB sent, %.1f ms\n",
                     scene.image.width, scene.image.height,
                     std::string(to_string(scene.mode)).c_str(), stats.ranks,
                     static_cast<unsigned long long>(stats.samples), stats.render_ms_min,
                     stats.render_ms_max, stats.composite_ms,
                     double(stats.bytes_sent) * 1e-6, stats.frame_ms);
}

namespace {

// The cases of `volvis bench --mpi`: the modes the suite times, at three image sizes for
// compositing, on one volume.
struct MpiCase {
    std::string mode;  // a render mode, or composite-phong
    int size = 512;
    std::string name(const std::string& volume) const {
        return str_cat(volume, "/", mode, "/", size);
    }
};

std::vector<MpiCase> mpi_cases(bool quick) {
    std::vector<MpiCase> cases = {
        {"composite"}, {"composite-phong"}, {"mip"}, {"iso"}, {"composite", 256}};
    if (!quick) cases.push_back({"composite", 1024});
    return cases;
}

// The suite's volumes by name, as files or built-in volumes that ranks can read; their
// transfer function and iso value as the suite sets them.
struct MpiVolume {
    std::string path;
    io::ReadOptions options;
    TransferFunction1D transfer_function;
    std::optional<float> iso;
};

MpiVolume mpi_volume(const DistributedBench& b) {
    const std::string name = b.volume.empty() ? "ct-like-256" : b.volume;
    MpiVolume v{name, {}, {}, {}};
    std::smatch m;
    if (name == "cthead") {
        v.path = b.datasets + "/CThead/CThead";
        v.options.slice_stack = true;
        v.options.raw = io::RawLayout{
            {256, 256, 0}, VoxelType::Int16, io::ByteOrder::Big, 0, {1.f, 1.f, 2.f}};
        v.transfer_function = ct_transfer_function(500.f, 1150.f, 3272.f);
        v.iso = 1150.f;
    } else if (std::regex_match(name, m, std::regex("ct-like-([0-9]+)"))) {
        const int n = std::stoi(m[1]);
        v.path = str_cat("builtin:ct-like:", n);
        v.transfer_function = n <= 256 ? ct_transfer_function(50.f, 150.f, 255.f)
                                       : ct_transfer_function(800.f, 2400.f, 4095.f);
        v.iso = n <= 256 ? 150.f : 2400.f;
    }
    return v;
}

Scene case_scene(const MpiCase& c, const MpiVolume& v) {
    Scene scene;
    scene.mode = parse_render_mode(c.mode == "composite-phong" ? "composite" : c.mode);
    scene.shading.model =
        c.mode == "composite" ? ShadingModel::None : ShadingModel::Phong;
    scene.sampling.preintegration = false;  // sample by sample, as the cases always have
    scene.image.width = scene.image.height = c.size;
    scene.view.elevation = 20.f;
    if (!v.transfer_function.empty()) scene.transfer_function = v.transfer_function;
    scene.iso.value = v.iso;
    return scene;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void run_distributed_bench(const DistributedBench& b) {
    const bool rank_0 = is_rank_0();
    const int frames = b.frames > 0 ? b.frames : (b.quick ? 3 : 5);
    const MpiVolume v = mpi_volume(b);
    std::vector<std::pair<std::string, Scene> > scenes;
    collectively([&] {
        std::optional<std::regex> filter;
        if (!b.filter.empty()) filter.emplace(b.filter);
        if (!b.scene_file.empty()) {
            scenes.emplace_back(str_cat(b.volume, "/", b.scene_file),
                                read_scene_file(b.scene_file));
            return;
        }
        const std::string volume = b.volume.empty() ? "ct-like-256" : b.volume;
        for (const MpiCase& c : mpi_cases(b.quick))
            if (!filter || std::regex_search(c.name(volume), *filter))
                scenes.emplace_back(c.name(volume), case_scene(c, v));
    });
    if (b.list) {
        if (rank_0)
            for (const auto& [name, scene] : scenes) std::printf("%s\n", name.c_str());
        return;
    }
    int ghost = 0;
    for (const auto& [name, scene] : scenes)
        ghost = std::max(ghost, distributed::ghost_voxels(scene));
    const auto load_start = std::chrono::steady_clock::now();
    DistributedVolume volume(v.path, v.options, ghost);
    const double load_ms = std::chrono::duration<double, std::milli>(
                               std::chrono::steady_clock::now() - load_start)
                               .count();
    const int ranks = volume.split().count();
    if (rank_0) {
        const Vec3i d = volume.dims(), p = volume.part().dims();
        std::printf(
            "%s: %dx%dx%d voxels on %d ranks (%s), rank 0's part %dx%dx%d, "
            "loaded in %.0f ms\n",
            v.path.c_str(), d.x, d.y, d.z, ranks,
            volume.read_by_offsets() ? "bricks read by offsets"
                                     : "read by rank 0, scattered",
            p.x, p.y, p.z, load_ms);
        if (b.in_turn) std::printf("the ranks render in turn, each alone\n");
        std::printf("%-34s %5s %17s %17s %9s %8s %9s %8s\n", "case", "frame", "render ms",
                    "render cpu ms", "composite", "sent", "frame", "samples");
        std::printf("%-34s %5s %8s %8s %8s %8s %9s %8s %9s %8s\n", "", "", "min", "max",
                    "min", "max", "ms", "MB", "ms", "M");
    }
    // One line of the table: a frame's figures, or their medians.
    auto print = [](const std::string& name, const std::string& frame, double render_min,
                    double render_max, double cpu_min, double cpu_max, double composite,
                    std::uint64_t sent, double frame_ms, std::uint64_t samples) {
        std::printf("%-34s %5s %8.2f %8.2f %8.2f %8.2f %9.2f %8.2f %9.2f %8.2f\n",
                    name.c_str(), frame.c_str(), render_min, render_max, cpu_min, cpu_max,
                    composite, double(sent) * 1e-6, frame_ms, double(samples) * 1e-6);
    };
    RenderOptions options;
    options.threads = b.threads;
    nlohmann::json results = nlohmann::json::array();
    for (auto& [name, input] : scenes) {
        Scene scene = volume.resolve(input);
        // Two untimed frames, as the suite: the first builds the gradients, min/max grid
        // and classification, the second the cell codes.
        for (int warm_up = 0; warm_up < 2; ++warm_up) volume.render_rgba8(scene, options);
        const float azimuth = scene.view.azimuth;
        std::vector<double> render_min, render_max, cpu_min, cpu_max, composite, frame;
        std::vector<std::uint64_t> sent, samples;
        for (int i = 0; i < frames; ++i) {
            if (b.scene_file.empty())
                scene.view.azimuth = azimuth + 360.f * float(i) / float(frames) + 15.f;
            FrameStats s;
            volume.render_rgba8(scene, options, &s, b.in_turn);
            render_min.push_back(s.render_ms_min), render_max.push_back(s.render_ms_max);
            cpu_min.push_back(s.render_cpu_ms_min),
                cpu_max.push_back(s.render_cpu_ms_max);
            composite.push_back(s.composite_ms), frame.push_back(s.frame_ms);
            sent.push_back(s.bytes_sent), samples.push_back(s.samples);
            if (rank_0)
                print(name, std::to_string(i), s.render_ms_min, s.render_ms_max,
                      s.render_cpu_ms_min, s.render_cpu_ms_max, s.composite_ms,
                      s.bytes_sent, s.frame_ms, s.samples);
        }
        if (rank_0) {
            print(name, "med", median(render_min), median(render_max), median(cpu_min),
                  median(cpu_max), median(composite), sent.back(), median(frame),
                  samples.back());
            std::fflush(stdout);
        }
        results.push_back({{"name", name},
                           {"ranks", ranks},
                           {"render_ms_min", render_min},
                           {"render_ms_max", render_max},
                           {"render_cpu_ms_min", cpu_min},
                           {"render_cpu_ms_max", cpu_max},
                           {"composite_ms", composite},
                           {"frame_ms", frame},
                           {"bytes_sent", sent},
                           {"samples", samples},
                           {"median_frame_ms", median(frame)},
                           {"median_composite_ms", median(composite)}});
    }
    collectively([&] {
        if (!rank_0 || b.json.empty()) return;
        AtomicFile file(b.json);
        file.stream() << nlohmann::json{{"ranks", ranks},
                                        {"threads_per_rank", b.threads},
                                        {"ranks_in_turn", b.in_turn},
                                        {"frames", frames},
                                        {"load_ms", load_ms},
                                        {"results", results}}
                             .dump(2)
                      << "\n";
        file.commit();
    });
}

#endif

}  // namespace volvis::cli
