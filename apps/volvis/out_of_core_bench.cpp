#include "out_of_core_bench.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "out_of_core_render.h"
#include "volvis/distributed/out_of_core.h"
#include "volvis/distributed/part.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/resolve_scene.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/same_file.h"
#include "volvis/volume/finite_voxels.h"

namespace volvis::cli {

namespace {

// Drops the pages of `path` (every file under it, for a folder such as a Zarr store) from
// the page cache, so that the next reads come from the disk. Written pages are flushed
// first: the kernel drops only clean ones.
void drop_from_page_cache(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        for (const auto& entry : std::filesystem::recursive_directory_iterator(path, ec))
            if (entry.is_regular_file(ec)) drop_from_page_cache(entry.path().string());
        return;
    }
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw Error(path, "cannot be opened to drop it from the page cache");
    ::fdatasync(fd);
    const int failed = ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
    if (failed) throw Error(path, "cannot be dropped from the page cache");
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                     start)
        .count();
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Compositing with the CT look at fixed fractions of the volume's range (soft tissue
// faint from a fifth, bone nearly opaque from three fifths), unshaded, and MIP; 512^2,
// elevation 20. These two need no gradients, so no frame pays for measuring the
// volume's largest gradient (which reads every part).
std::vector<Scene> bench_scenes(ValueRange range) {
    const float span = range.max - range.min;
    Scene composite;
    composite.mode = RenderMode::Composite;
    composite.shading.model = ShadingModel::None;
    composite.sampling.preintegration = false;  // sample by sample
    composite.transfer_function =
        ct_transfer_function(range.min + 0.2f * span, range.min + 0.6f * span, range.max);
    Scene mip;
    mip.mode = RenderMode::Mip;
    for (Scene* s : {&composite, &mip}) {
        s->image.width = s->image.height = 512;
        s->view.elevation = 20.f;
    }
    return {composite, mip};
}

Scene turned(Scene scene, int direction, int directions) {
    scene.view.azimuth = 15.f + 360.f * float(direction) / float(directions);
    return scene;
}

// One kind of frame (cold, warm or in memory) of one mode, over the directions.
struct FrameSeries {
    std::vector<double> milliseconds;
    std::vector<std::uint64_t> bytes_read;
    std::vector<int> loaded, rendered;
    void add(const distributed::OutOfCoreStats& s) {
        milliseconds.push_back(s.milliseconds);
        bytes_read.push_back(s.bytes_read);
        loaded.push_back(s.loaded);
        rendered.push_back(s.rendered);
    }
    nlohmann::json to_json() const {
        return {{"median_ms", median(milliseconds)},
                {"frames_ms", milliseconds},
                {"bytes_read", bytes_read},
                {"parts_loaded", loaded},
                {"parts_rendered", rendered}};
    }
};

struct ModeResult {
    std::string mode;
    FrameSeries cold, warm;
    // The first, second and third frames of each view in memory.
    FrameSeries first_in_memory, second_in_memory, in_memory;
    std::vector<std::vector<std::uint8_t>> images;  // the warm frames, per direction
    bool same_images = true;                        // as the in-memory frames
};

}  // namespace

void run_out_of_core_bench(const OutOfCoreBenchRequest& r) {
    std::unique_ptr<const distributed::BrickSource> source =
        brick_source(r.path, r.read_options);
    if (!source)
        throw Error(r.path,
                    "is neither stored raw nor a Zarr store: it cannot be read in "
                    "parts");
    if (!r.json.empty()) {
        io::FileList inputs = source->files();
        inputs.push_back(r.path);
        check_outputs_spare_inputs({r.json}, inputs);
    }
    const std::vector<std::string> files = [&source] {
        io::FileList list = source->files();
        list.push_back(source->path());
        return list;
    }();
    const Vec3i dims = source->dims();
    const double gigavoxels = double(dims.x) * double(dims.y) * double(dims.z) * 1e-9;
    const std::uint64_t voxel_bytes = std::uint64_t(dims.x) * std::uint64_t(dims.y) *
                                      std::uint64_t(dims.z) * voxel_size(source->type());
    RenderOptions options;
    options.threads = r.threads;

    for (const std::string& f : files) drop_from_page_cache(f);
    auto start = std::chrono::steady_clock::now();
    // Unresolved scenes only say how many ghost voxels the parts need.
    int ghost = 0;
    for (const Scene& s : bench_scenes({0.f, 1.f}))
        ghost = std::max(ghost, distributed::ghost_voxels(s));
    auto volume = std::make_unique<distributed::OutOfCoreVolume>(
        std::move(source), r.read_options.max_memory, ghost);
    const double open_ms = milliseconds_since(start);
    const int parts = volume->part_count();
    std::vector<ModeResult> results;
    for (const Scene& unresolved : bench_scenes(volume->range())) {
        ModeResult result;
        result.mode = to_string(unresolved.mode);
        for (int d = 0; d < r.directions; ++d) {
            const Scene scene = volume->resolve(turned(unresolved, d, r.directions));
            distributed::OutOfCoreStats stats;
            volume->drop_cached_parts();
            for (const std::string& f : files) drop_from_page_cache(f);
            volume->render(scene, options, &stats);
            result.cold.add(stats);
            const Image image = volume->render(scene, options, &stats);
            result.warm.add(stats);
            result.images.push_back(image.to_rgba8(scene.image.background));
        }
        results.push_back(std::move(result));
    }
    const ValueRange range = volume->range();
    volume.reset();

    double load_ms = 0.0;
    if (r.in_memory) {
        // The whole volume, read as `volvis render` reads it within a budget that holds it.
        io::ReadOptions whole = r.read_options;
        whole.max_memory = std::numeric_limits<std::uint64_t>::max();
        start = std::chrono::steady_clock::now();
        Volume v = io::read_volume(r.path, whole);
        make_voxels_finite(v);
        const auto whole_volume = std::make_shared<const Volume>(std::move(v));
        load_ms = milliseconds_since(start);
        const std::vector<Scene> scenes = bench_scenes(range);
        for (std::size_t m = 0; m < scenes.size(); ++m) {
            ModeResult& result = results[m];
            for (int d = 0; d < r.directions; ++d) {
                const Scene scene =
                    resolve_scene(turned(scenes[m], d, r.directions), *whole_volume);
                // A fresh cache per view, as each cold frame has: its first frame derives
                // the brick grid and the classification, its second the cell codes, and
                // the third costs what every later frame does.
                FrameCache frames(whole_volume);
                for (FrameSeries* series :
                     {&result.first_in_memory, &result.second_in_memory,
                      &result.in_memory}) {
                    start = std::chrono::steady_clock::now();
                    const Image image = frames.render(scene, options);
                    distributed::OutOfCoreStats stats;
                    stats.milliseconds = milliseconds_since(start);
                    series->add(stats);
                    result.same_images =
                        result.same_images && image.to_rgba8(scene.image.background) ==
                                                  result.images[std::size_t(d)];
                }
            }
        }
    }

    std::printf(
        "%s: %dx%dx%d, %.2f Gvoxels, %.0f MB, %d parts within %.0f MB; opened "
        "in %.0f ms%s\n",
        r.path.c_str(), dims.x, dims.y, dims.z, gigavoxels, double(voxel_bytes) * 1e-6,
        parts, double(r.read_options.max_memory) * 1e-6, open_ms,
        r.in_memory ? str_cat(", read whole in ", int(load_ms), " ms").c_str() : "");
    std::printf("%-10s %-10s %10s %10s %8s %10s %14s %s\n", "mode", "frame", "median ms",
                "ms/Gvoxel", "x memory", "MB read", "parts loaded", "image");
    nlohmann::json modes = nlohmann::json::array();
    for (const ModeResult& result : results) {
        const double in_memory_ms =
            r.in_memory ? median(result.in_memory.milliseconds) : 0.0;
        auto line = [&](const char* kind, const FrameSeries& s, bool out_of_core) {
            const double ms = median(s.milliseconds);
            std::vector<double> megabytes, loaded;
            for (std::size_t i = 0; i < s.bytes_read.size(); ++i) {
                megabytes.push_back(double(s.bytes_read[i]) * 1e-6);
                loaded.push_back(s.loaded[i]);
            }
            std::printf("%-10s %-10s %10.1f %10.1f", result.mode.c_str(), kind, ms,
                        ms / gigavoxels);
            if (r.in_memory)
                std::printf(" %8.2f", ms / in_memory_ms);
            else
                std::printf(" %8s", "-");
            if (out_of_core)
                std::printf(
                    " %10.1f %8.0f of %3d %s", median(megabytes), median(loaded), parts,
                    r.in_memory ? (result.same_images ? "same" : "DIFFERENT") : "-");
            std::printf("\n");
        };
        line("cold", result.cold, true);
        line("warm", result.warm, true);
        if (r.in_memory) {
            line("memory-1st", result.first_in_memory, false);
            line("memory-2nd", result.second_in_memory, false);
            line("memory", result.in_memory, false);
        }
        nlohmann::json m = {{"mode", result.mode},
                            {"cold", result.cold.to_json()},
                            {"warm", result.warm.to_json()}};
        if (r.in_memory) {
            m["in_memory_first"] = result.first_in_memory.to_json();
            m["in_memory_second"] = result.second_in_memory.to_json();
            m["in_memory"] = result.in_memory.to_json();
            m["same_images"] = result.same_images;
        }
        modes.push_back(std::move(m));
    }
    std::fflush(stdout);
    if (!r.json.empty()) {
        nlohmann::json out = {{"volume", r.path},
                              {"dims", {dims.x, dims.y, dims.z}},
                              {"voxel_bytes", voxel_bytes},
                              {"budget", r.read_options.max_memory},
                              {"parts", parts},
                              {"directions", r.directions},
                              {"open_ms", open_ms},
                              {"modes", modes}};
        if (r.in_memory) out["load_ms"] = load_ms;
        AtomicFile file(r.json);
        file.stream() << out.dump(2) << "\n";
        file.commit();
    }
}

}  // namespace volvis::cli
