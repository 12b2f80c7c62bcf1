#include "out_of_core_render.h"

#include <cstdio>
#include <filesystem>

#include "volvis/distributed/out_of_core.h"
#include "volvis/distributed/part.h"
#include "volvis/io/ome_zarr.h"
#include "volvis/io/png.h"
#include "volvis/scene/scene_json.h"
#include "volvis/scene/scene_overrides.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/same_file.h"

namespace volvis::cli {

std::unique_ptr<const distributed::BrickSource> brick_source(
    const std::string& path, const io::ReadOptions& options) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec) && io::sniff_zarr_folder(path))
        return std::make_unique<distributed::ZarrBrickSource>(path, options);
    if (std::optional<io::RawSource> raw = io::raw_source(path, options))
        return std::make_unique<distributed::RawBrickSource>(path, std::move(*raw),
                                                             options);
    return nullptr;
}

std::unique_ptr<const distributed::BrickSource> out_of_core_source(
    const std::string& path, const io::ReadOptions& options) {
    std::unique_ptr<const distributed::BrickSource> source = brick_source(path, options);
    if (!source) return nullptr;
    const Vec3i d = source->dims();
    const std::uint64_t bytes = std::uint64_t(d.x) * std::uint64_t(d.y) *
                                std::uint64_t(d.z) * voxel_size(source->type());
    return bytes > options.max_memory ? std::move(source) : nullptr;
}

void run_out_of_core_render(const RenderRequest& r,
                            std::unique_ptr<const distributed::BrickSource> source) {
    const io::ReadOptions read_options = r.read_options();
    Scene scene = r.scene();
    io::FileList inputs = r.inputs;
    const io::FileList files = source->files();
    inputs.insert(inputs.end(), files.begin(), files.end());
    distributed::OutOfCoreVolume volume(std::move(source), read_options.max_memory,
                                        distributed::ghost_voxels(scene));
    if (r.transfer_function)
        scene.transfer_function =
            resolve_transfer_function(*r.transfer_function, volume.range());
    scene = volume.resolve(scene);
    std::vector<std::string> outputs = {r.output};
    if (!r.dump_scene.empty()) outputs.push_back(r.dump_scene);
    check_outputs_spare_inputs(outputs, inputs);
    if (!r.dump_scene.empty()) write_scene_file(scene, r.dump_scene);

    RenderOptions options;
    options.threads = r.threads;
    distributed::OutOfCoreStats stats;
    const Image image = volume.render(scene, options, &stats);
    io::write_png(r.output, {image.width(), image.height(),
                             image.to_rgba8(scene.image.background)});
    // With the image (or the scene) on standard output, the statistics go to stderr.
    const bool stdout_taken =
        is_standard_output(r.output) || is_standard_output(r.dump_scene);
    if (r.stats)
        std::fprintf(stdout_taken ? stderr : stdout,
                     "%dx%d %s: out of core, %d parts (%d rendered, %d empty, %d "
                     "occluded, %d read: %.1f MB), %llu samples, %.1f ms\n",
                     image.width(), image.height(),
                     std::string(to_string(scene.mode)).c_str(), stats.parts,
                     stats.rendered, stats.empty, stats.occluded, stats.loaded,
                     double(stats.bytes_read) * 1e-6,
                     static_cast<unsigned long long>(stats.samples), stats.milliseconds);
}

}  // namespace volvis::cli
