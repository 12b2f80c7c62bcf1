#include "out_of_core_render.h"

#include <cstdio>

#include "volvis/distributed/out_of_core.h"
#include "volvis/distributed/part.h"
#include "volvis/io/png.h"
#include "volvis/scene/scene_json.h"
#include "volvis/scene/scene_overrides.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/same_file.h"

namespace volvis::cli {

std::optional<io::RawSource> out_of_core_source(const std::string& path,
                                                const io::ReadOptions& options) {
    std::optional<io::RawSource> source = io::raw_source(path, options);
    if (!source) return std::nullopt;
    const io::RawLayout& l = source->layout;
    const std::uint64_t bytes = std::uint64_t(l.dims.x) * std::uint64_t(l.dims.y) *
                                std::uint64_t(l.dims.z) * voxel_size(l.type);
    if (bytes <= options.max_memory) return std::nullopt;
    return source;
}

void run_out_of_core_render(const RenderRequest& r, io::RawSource source) {
    const io::ReadOptions read_options = r.read_options();
    Scene scene = r.scene();
    io::FileList inputs = r.inputs;
    inputs.push_back(r.volume);
    inputs.insert(inputs.end(), source.files.begin(), source.files.end());
    distributed::OutOfCoreVolume volume(std::move(source), read_options,
                                        read_options.max_memory,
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
