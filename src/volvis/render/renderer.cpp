#include "volvis/render/renderer.h"

#include <chrono>
#include <optional>

#include "volvis/render/frame.h"
#include "volvis/render/integrators/integrators.h"
#include "volvis/render/lighting_volume.h"
#include "volvis/util/error.h"

namespace volvis {

namespace {

// The frame of `scene` (resolved) but for its classification.
Frame make_frame(const Accelerator& accelerator, const Scene& scene,
                 const RenderOptions& options) {
    const Volume& volume = accelerator.volume();
    // A part takes the camera, the range and the largest gradient from the whole volume,
    // its voxels from itself (VolumePart).
    const VolumePart* part = options.part ? &*options.part : nullptr;
    const Vec3i dims = part ? part->whole_dims : volume.dims();
    Vec3f spacing = volume.spacing();
    Vec3f extent = Vec3f(dims - Vec3i(1, 1, 1)) * spacing;
    float reference_step = min_component(spacing);

    const IndexBox whole{{0.f, 0.f, 0.f}, Vec3f(dims - Vec3i(1, 1, 1))};
    IndexBox box = whole;
    if (part) {
        const Vec3f offset(part->offset);
        box = {max(box.lo, offset),
               min(box.hi, offset + Vec3f(volume.dims() - Vec3i(1, 1, 1)))};
    }
    if (options.brick)
        box = {max(box.lo, options.brick->lo), min(box.hi, options.brick->hi)};

    Frame frame{scene,
                Camera(scene.view, extent, scene.image.width, scene.image.height),
                Vec3f(1.f, 1.f, 1.f) / spacing,
                box,
                scene.sampling.step * reference_step,
                scene.sampling.step,
                scene.iso.tolerance * reference_step,
                part ? part->whole_range : volume.range()};
    if (!accelerator.prepared_for(scene))
        throw Error("render: the accelerator is not prepared for the scene");
    if (mode_uses_gradients(scene)) {
        frame.gradients = accelerator.gradients();
        frame.max_gradient =
            part ? part->whole_max_gradient : frame.gradients->max_magnitude();
    }
    if (scene.mode == RenderMode::TransferFunction2D)
        frame.lut2d = LookupTable2D(scene.transfer_function_2d, frame.range.min,
                                    frame.range.max, frame.max_gradient);
    else
        frame.lut =
            LookupTable1D(scene.transfer_function, frame.range.min, frame.range.max,
                          scene.sampling.step, preintegrates(scene));
    frame.grid = options.empty_space_skipping
                     ? accelerator.min_max_grid(scene)
                     : std::make_shared<const MinMaxGrid>(MinMaxGrid::unbounded());
    frame.packets = options.packets;
    frame.packet_offsets_fit = packet_offsets_fit(volume.dims()) && !options.wide_offsets;
    frame.voxels = Grid(volume.dims());
    if (options.packets) frame.voxel_pairs = accelerator.voxel_pairs(scene);
    if (part) {
        frame.part = true;
        frame.whole = whole;
        frame.part_offset = Vec3f(part->offset);
    }
    frame.mip_values = options.mip_values;
    frame.in_front = options.in_front;
    return frame;
}

// The scene resolved for the volume: for a part, the caller resolved it for the whole
// volume, whose defaults the part alone would not give.
Scene resolved_scene(const Scene& scene, const Volume& volume,
                     const RenderOptions& options) {
    if (options.part && (scene.image.width <= 0 || scene.image.height <= 0 ||
                         scene.transfer_function.empty() ||
                         scene.transfer_function_2d.empty() || !scene.iso.value))
        throw Error("render: the scene of a part must be resolved for the whole volume");
    return resolve_scene(scene, volume);
}

// Path tracing: the frame's samples added to the caller's accumulation, or taken alone;
// the image is the mean of all the samples summed.
Image path_trace(Frame& frame, const Volume& volume, const RenderOptions& options,
                 RenderStats& stats) {
    const int width = frame.scene.image.width, height = frame.scene.image.height;
    SampleAccumulation alone;
    SampleAccumulation& accumulation =
        options.accumulation ? *options.accumulation : alone;
    const bool before = accumulation.samples > 0;
    if (before &&
        (accumulation.sum.width() != width || accumulation.sum.height() != height))
        throw Error("render: the accumulated samples are of another image size");
    frame.sums_before = before ? &accumulation.sum : nullptr;
    frame.first_sample = accumulation.samples;
    frame.sample_count =
        options.samples > 0 ? options.samples : frame.scene.pathtrace.samples;
    Image sums(width, height, false, Image::Unwritten{});
    render_path_trace(frame, volume, sums, options, stats);
    if (stats.cancelled) return Image(width, height, options.depth);
    accumulation.sum = std::move(sums);
    accumulation.samples += frame.sample_count;
    Image mean(width, height, options.depth, Image::Unwritten{});
    const float scale = 1.f / float(accumulation.samples);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const Rgba& sum = accumulation.sum.at(x, y);
            mean.at(x, y) = {sum.r * scale, sum.g * scale, sum.b * scale, sum.a * scale};
        }
    return mean;
}

// render() of a frame that holds its classification (Frame::bricks), timed from
// `start`.
Image render_frame(Frame& frame, const Volume& volume, const RenderOptions& options,
                   std::chrono::steady_clock::time_point start, RenderStats* stats_out) {
    const Scene& scene = frame.scene;
    // Path tracing follows light from anywhere in the volume to anywhere else, which a
    // part alone cannot.
    if (scene.mode == RenderMode::PathTrace &&
        (options.part || options.brick || options.in_front))
        throw Error("render: path tracing renders whole volumes, not parts or bricks");
    std::optional<LightingVolume> lighting;
    if (scene.shading.lit_by_volume() &&
        (scene.mode == RenderMode::Composite || scene.mode == RenderMode::Isosurface)) {
        // A part's voxels are not all that lies between its samples and the light.
        if (options.part)
            throw Error("render: shadows and ambient occlusion need the whole volume");
        lighting.emplace(frame, volume);
        frame.lighting = &*lighting;
    }
    if (options.in_front && ((scene.mode != RenderMode::Composite &&
                              scene.mode != RenderMode::TransferFunction2D) ||
                             options.in_front->width() != scene.image.width ||
                             options.in_front->height() != scene.image.height))
        throw Error("render: an image in front is for compositing a frame of its size");

    // The integrators write every pixel.
    RenderStats stats;
    Image image = scene.mode == RenderMode::PathTrace
                      ? path_trace(frame, volume, options, stats)
                      : Image(scene.image.width, scene.image.height, options.depth,
                              Image::Unwritten{});
    switch (scene.mode) {
        case RenderMode::Slicer:
            render_slicer(frame, volume, image, options, stats);
            break;
        case RenderMode::Mip:
            render_mip(frame, volume, image, options, stats);
            break;
        case RenderMode::Composite:
            render_composite(frame, volume, image, options, stats);
            break;
        case RenderMode::Isosurface:
            render_isosurface(frame, volume, image, options, stats);
            break;
        case RenderMode::TransferFunction2D:
            render_transfer_function_2d(frame, volume, image, options, stats);
            break;
        case RenderMode::PathTrace:
            break;  // traced above
    }
    stats.milliseconds = std::chrono::duration<double, std::milli>(
                             std::chrono::steady_clock::now() - start)
                             .count();
    if (stats_out) *stats_out = stats;
    return image;
}

}  // namespace

void color_mip_values(Image& image, const Scene& scene, ValueRange range) {
    const LookupTable1D lut(scene.transfer_function, range.min, range.max,
                            scene.sampling.step);
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            Rgba& pixel = image.at(x, y);
            if (pixel.a > 0.f)
                pixel = value_color(pixel.r, scene.mip.use_transfer_function, lut, range);
        }
}

std::shared_ptr<const BrickClassification> classify(
    const Accelerator& accelerator, const Scene& input, const RenderOptions& options,
    std::shared_ptr<const BrickClassification> previous) {
    const Scene scene = resolved_scene(input, accelerator.volume(), options);
    const Frame frame = make_frame(accelerator, scene, options);
    return classify(frame, accelerator.volume(), std::move(previous));
}

Image render(const Accelerator& accelerator, const BrickClassification& classification,
             const Scene& input, const RenderOptions& options, RenderStats* stats_out) {
    auto start = std::chrono::steady_clock::now();
    const Scene scene = resolved_scene(input, accelerator.volume(), options);
    Frame frame = make_frame(accelerator, scene, options);
    // A classification of another grid (volume, filter, skipping) or for other table
    // entries or iso value would skip what is visible.
    if (!options.empty_space_skipping) {
        if (classification.grid->brick_count() != frame.grid->brick_count() ||
            classification.mode != scene.mode)
            throw Error("render: the classification was made for another scene");
        frame.grid = classification.grid;
    } else if (!classification.made_for(classification_key(frame))) {
        throw Error("render: the classification was made for another scene");
    }
    frame.bricks = &classification;
    return render_frame(frame, accelerator.volume(), options, start, stats_out);
}

Image render(std::shared_ptr<const Volume> volume, const Scene& scene,
             const RenderOptions& options, RenderStats* stats) {
    return FrameCache(std::move(volume)).render(scene, options, stats);
}

Image FrameCache::render(const Scene& input, const RenderOptions& options,
                         RenderStats* stats_out) {
    auto start = std::chrono::steady_clock::now();
    const Scene scene = resolved_scene(input, accelerator_.volume(), options);
    accelerator_.prepare(scene);
    // One frame serves the classification and the render: its tables are made once.
    Frame frame = make_frame(accelerator_, scene, options);
    std::shared_ptr<const BrickClassification> classification =
        volvis::classify(frame, accelerator_.volume(),
                         options.empty_space_skipping ? classification_ : nullptr);
    if (options.empty_space_skipping) classification_ = classification;
    frame.bricks = classification.get();
    return render_frame(frame, accelerator_.volume(), options, start, stats_out);
}

}  // namespace volvis
