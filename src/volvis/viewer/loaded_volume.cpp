#include "volvis/viewer/loaded_volume.h"

#include <cmath>
#include <filesystem>
#include <span>

#include "volvis/io/ome_zarr.h"
#include "volvis/render/camera.h"
#include "volvis/volume/finite_voxels.h"

namespace volvis::viewer {

namespace {

Vec3f world_box(const Volume& volume) {
    return Vec3f(volume.dims() - Vec3i(1, 1, 1)) * volume.spacing();
}

// Gives a coarse level the range of the level it stands for: a 2x2x2 mean lies within
// it, and the transfer functions' tables and the grey ramps span it at every level.
void set_range(Volume& volume, ValueRange range) {
    ValueRangeAccumulator accumulator;
    const float ends[] = {range.min, range.max};
    accumulator.add(std::as_bytes(std::span(ends)), VoxelType::Float32);
    volume.set_range(accumulator);
}

// The gradients are computed here, off the interface thread, rather than by the first
// frame; the renderer reuses them.
std::shared_ptr<FrameCache> prepared_frames(Volume volume) {
    auto frames =
        std::make_shared<FrameCache>(std::make_shared<const Volume>(std::move(volume)));
    frames->accelerator().prepare_gradients();
    return frames;
}

bool halves(const Volume& volume) {
    const Vec3i dims = volume.dims();
    return dims.x > 1 && dims.y > 1 && dims.z > 1;
}

// An OME-Zarr group with a pyramid (not one level of it, nor a plain array).
std::optional<io::ZarrStore> pyramid(const std::string& name,
                                     const io::ReadOptions& options) {
    if (!std::filesystem::is_directory(name) || !io::sniff_zarr_folder(name))
        return std::nullopt;
    io::ZarrStore store = io::ZarrStore::open(name, options);
    if (store.levels() < 2) return std::nullopt;
    return store;
}

Volume read_level(const std::string& name, const io::ReadOptions& options, int level) {
    Volume volume = io::read_volume(
        (std::filesystem::path(name) / std::to_string(level)).string(), options);
    make_voxels_finite(volume);
    return volume;
}

LoadedVolume with_statistics(std::string name, std::shared_ptr<FrameCache> frames,
                             std::shared_ptr<FrameCache> coarse_frames,
                             Vec3f world_extent, float world_spacing) {
    const Volume& volume = frames->volume();
    const GradientField& gradients = frames->accelerator().prepare_gradients();
    DataDrivenPresets presets = data_driven_presets(volume);
    const ViewSettings view = opening_view(volume, presets.defaults.transfer_function);
    return {std::move(name),
            frames,
            std::move(coarse_frames),
            world_extent,
            world_spacing,
            world_extent == world_box(volume),
            Histogram1D::of(volume, kHistogramBins),
            JointHistogram(volume, gradients, kHistogramBins, kJointGradientBins),
            std::move(presets),
            view};
}

}  // namespace

LoadedVolume load_volume(const std::string& name, const io::ReadOptions& options,
                         std::uint64_t preview_voxels) {
    if (std::optional<int> level = preview_level(name, options, preview_voxels))
        return load_store_level(name, options, *level);
    Volume read = io::read_volume(name, options);
    make_voxels_finite(read);
    std::optional<io::ZarrStore> store = pyramid(name, options);
    std::optional<Volume> coarse;
    if (store)
        coarse = read_level(name, options, 1);
    else if (halves(read))
        coarse = io::downsample_2x(read);
    if (coarse) set_range(*coarse, read.range());
    const Vec3f extent = world_box(read);
    const float spacing = min_component(read.spacing());
    return with_statistics(name, prepared_frames(std::move(read)),
                           coarse ? prepared_frames(std::move(*coarse)) : nullptr, extent,
                           spacing);
}

std::optional<int> preview_level(const std::string& name, const io::ReadOptions& options,
                                 std::uint64_t max_voxels) {
    std::optional<io::ZarrStore> store = pyramid(name, options);
    auto voxels = [&](int level) {
        const Vec3i dims = store->level(level).dims;
        return std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z);
    };
    if (!store || voxels(0) <= max_voxels) return std::nullopt;
    int level = 1;
    while (level + 1 < store->levels() && voxels(level) > max_voxels) ++level;
    return level;
}

LoadedVolume load_store_level(const std::string& name, const io::ReadOptions& options,
                              int level) {
    io::ZarrStore store = io::ZarrStore::open(name, options);
    const io::ZarrLevel& full = store.level(0);
    Volume volume = read_level(name, options, level);
    std::optional<Volume> coarse;
    if (level + 1 < store.levels())
        coarse = read_level(name, options, level + 1);
    else if (halves(volume))
        coarse = io::downsample_2x(volume);
    if (coarse) set_range(*coarse, volume.range());
    return with_statistics(name, prepared_frames(std::move(volume)),
                           coarse ? prepared_frames(std::move(*coarse)) : nullptr,
                           Vec3f(full.dims - Vec3i(1, 1, 1)) * full.spacing,
                           min_component(full.spacing));
}

std::shared_ptr<FrameCache> load_full_resolution(const LoadedVolume& loaded,
                                                 const io::ReadOptions& options) {
    io::ZarrStore store = io::ZarrStore::open(loaded.name, options);
    int level = 0;
    while (level + 1 < store.levels() &&
           checked_volume_bytes(loaded.name, store.level(level).dims.x,
                                store.level(level).dims.y, store.level(level).dims.z,
                                store.level(level).type) > options.max_memory)
        ++level;
    return std::make_shared<FrameCache>(
        std::make_shared<const Volume>(read_level(loaded.name, options, level)));
}

LevelJob level_job(const LoadedVolume& loaded, const Scene& scene, int volume_level) {
    LevelJob job{loaded.frames, scene};
    if (volume_level > 0 && loaded.coarse_frames)
        job.frames = loaded.coarse_frames;
    else if (volume_level > 0)
        job.scene.sampling.step = std::min(scene.sampling.step * 2.f, 100.f);
    job.scene = scene_for_level(job.scene, loaded.world_extent, loaded.world_spacing,
                                job.frames->volume());
    return job;
}

Scene scene_for_level(const Scene& scene, Vec3f world_extent, float world_spacing,
                      const Volume& level) {
    const Vec3f level_extent = world_box(level);
    const float ratio = min_component(level.spacing()) / world_spacing;
    if (level_extent == world_extent && ratio == 1.f) return scene;
    Scene reduced = scene;
    // The camera the full resolution has, which Camera would otherwise place and size by
    // the level's box: a look-at (already rolled), and for orthographic views the zoom
    // that gives the level's diagonal the same image-plane size.
    const Camera camera(scene.view, world_extent, scene.image.width, scene.image.height);
    reduced.view.look_at = LookAt{camera.eye(), camera.target(), camera.up()};
    reduced.view.roll = 0.f;
    if (scene.view.projection == Projection::Orthographic)
        reduced.view.zoom *=
            std::max(length(level_extent), 1e-6f) / std::max(length(world_extent), 1e-6f);
    // Opacity a per reference step of the full resolution lets (1 - a)^ratio through
    // over a step of the level, `ratio` times as long.
    auto thicker = [ratio](float opacity) {
        return 1.f - std::pow(1.f - opacity, ratio);
    };
    std::vector<ControlPoint> points = scene.transfer_function.points();
    for (ControlPoint& point : points) point.color.a = thicker(point.color.a);
    if (!points.empty())
        reduced.transfer_function = TransferFunction1D(std::move(points));
    std::vector<TriangleWidget> widgets = scene.transfer_function_2d.widgets();
    for (TriangleWidget& widget : widgets) widget.opacity = thicker(widget.opacity);
    if (!widgets.empty())
        reduced.transfer_function_2d = TransferFunction2D(std::move(widgets));
    return reduced;
}

}  // namespace volvis::viewer
