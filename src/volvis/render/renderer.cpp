#include "volvis/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "volvis/render/camera.h"
#include "volvis/render/lookup_tables.h"
#include "volvis/render/shading.h"
#include "volvis/sample/filters.h"

namespace volvis {

namespace {

constexpr int kTileSize = 32;

// A well-mixed hash of the pixel, mapped to [0, 1): the jitter of a ray depends on
// nothing but its pixel, so images do not change with the thread count.
float pixel_hash(int x, int y) {
    std::uint32_t h = std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return float(h >> 8) * (1.f / 16777216.f);
}

Rgba premultiplied(Rgb c, float a) { return {c.r * a, c.g * a, c.b * a, a}; }

// What one ray yields: its colour, and the world distance along it to the first visible
// sample (the surface, the maximum, the slice), infinite where nothing is visible.
struct Pixel {
    Rgba color;
    float depth = std::numeric_limits<float>::infinity();
};

// Everything a frame needs that does not depend on the pixel, set up once.
struct Frame {
    const Scene& scene;
    Camera camera;
    Vec3f inv_spacing;
    IndexBox box;
    float step;        // between samples, world units
    float step_ratio;  // step over the reference step (one voxel of the smallest spacing)
    float tolerance;   // bisection tolerance, world units
    ValueRange range;
    const GradientField* gradients = nullptr;  // null when the mode does not shade
    float max_gradient = 0.f;
    LookupTable1D lut{};
    LookupTable2D lut2d{};
};

// The per-mode ray integrators for one reconstruction filter.
template <typename Filter>
class Tracer {
  public:
    Tracer(const Frame& frame, Filter filter) : f_(frame), filter_(filter) {}

    Pixel trace(int px, int py, RenderStats& stats) const {
        Ray ray = f_.camera.ray(float(px), float(py));
        Vec3f origin = ray.origin * f_.inv_spacing,
              direction = ray.direction * f_.inv_spacing;
        float t_enter, t_exit;
        if (!intersect_box(origin, direction, f_.box.lo, f_.box.hi, t_enter, t_exit))
            return {};
        ++stats.rays;
        Segment s{origin, direction, -ray.direction, t_enter, t_exit};
        switch (f_.scene.mode) {
            case RenderMode::Slicer:
                return slice(s, stats);
            case RenderMode::Mip:
                return mip(s, first_sample(s, px, py), stats);
            case RenderMode::Composite:
                return needs_gradient(f_.scene.shading)
                           ? composite<true>(s, first_sample(s, px, py), stats)
                           : composite<false>(s, first_sample(s, px, py), stats);
            case RenderMode::Isosurface:
                return isosurface(s, first_sample(s, px, py), stats);
            case RenderMode::TransferFunction2D:
                return composite_2d(s, first_sample(s, px, py), stats);
        }
        return {};
    }

  private:
    // A ray clipped to the box, in index space, parametrised by world distance t.
    struct Segment {
        Vec3f origin, direction;
        Vec3f to_eye;  // world space, unit length
        float t_enter, t_exit;
        Vec3f at(float t) const { return origin + direction * t; }
    };

    // The first sample lies on the global grid t = k * step (so neighbouring rays sample
    // common planes), shifted by the pixel's jitter if enabled.
    float first_sample(const Segment& s, int px, int py) const {
        float offset = f_.scene.sampling.jitter ? pixel_hash(px, py) : 0.f;
        return (std::ceil(s.t_enter / f_.step - offset) + offset) * f_.step;
    }
    int sample_count(const Segment& s, float t0) const {
        return t0 > s.t_exit ? 0 : int((s.t_exit - t0) / f_.step) + 1;
    }

    Vec3f gradient(Vec3f p) const {
        if constexpr (requires { filter_.gradient(p); }) {
            if (f_.scene.sampling.cubic_gradient)
                return filter_.gradient(p) * f_.inv_spacing;
        }
        return f_.gradients->interpolate(p);
    }

    float normalised(float v) const {
        float span = f_.range.max - f_.range.min;
        return span > 0.f ? std::clamp((v - f_.range.min) / span, 0.f, 1.f) : 0.f;
    }

    // Grey over the volume's range (opaque), or the transfer function's colour.
    Rgba map_value(float v, bool use_transfer_function) const {
        if (!use_transfer_function) {
            float g = normalised(v);
            return {g, g, g, 1.f};
        }
        const Rgba& c = f_.lut.entry(f_.lut.index(v));
        return premultiplied(c.rgb(), c.a);
    }

    Pixel slice(const Segment& s, RenderStats& stats) const {
        // The plane through the view target facing the viewer.
        Vec3f forward = f_.camera.forward();
        Ray ray{s.origin / f_.inv_spacing, -s.to_eye};
        float t =
            dot(f_.camera.target() - ray.origin, forward) / dot(ray.direction, forward);
        if (!(t >= s.t_enter && t <= s.t_exit)) return {};
        ++stats.samples;
        return {map_value(filter_(s.at(t)), f_.scene.slicer.use_transfer_function), t};
    }

    Pixel mip(const Segment& s, float t0, RenderStats& stats) const {
        int n = sample_count(s, t0);
        if (n == 0) return {};
        float best = -std::numeric_limits<float>::infinity(), t_best = t0;
        int k = 0;
        // Nothing can exceed the volume's maximum: stop once it is reached.
        for (; k < n && best < f_.range.max; ++k) {
            float t = t0 + k * f_.step, v = filter_(s.at(t));
            if (v > best) best = v, t_best = t;
        }
        stats.samples += k;
        return {map_value(best, f_.scene.mip.use_transfer_function), t_best};
    }

    template <bool kUsesGradient>
    Pixel composite(const Segment& s, float t0, RenderStats& stats) const {
        const ShadingSettings& shading = f_.scene.shading;
        const bool enhanced = shading.boundary.enabled || shading.silhouette.enabled;
        float threshold = f_.scene.sampling.early_termination;
        Pixel out;
        int n = sample_count(s, t0), k = 0;
        for (; k < n && out.color.a < threshold; ++k) {
            float t = t0 + k * f_.step;
            Vec3f p = s.at(t);
            int i = f_.lut.index(filter_(p));
            float alpha = f_.lut.corrected_alpha(i);
            if (alpha <= 0.f) continue;
            Rgb color = f_.lut.entry(i).rgb();
            if constexpr (kUsesGradient) {
                Vec3f g = gradient(p);
                if (enhanced)
                    alpha = correct_opacity(
                        std::min(
                            f_.lut.entry(i).a *
                                enhancement_factor(shading, g, f_.max_gradient, s.to_eye),
                            1.f),
                        f_.step_ratio);
                color = shade(shading, color, g, s.to_eye);
            }
            accumulate(out, t, color, alpha);
        }
        stats.samples += k;
        return out;
    }

    Pixel composite_2d(const Segment& s, float t0, RenderStats& stats) const {
        const ShadingSettings& shading = f_.scene.shading;
        float threshold = f_.scene.sampling.early_termination;
        Pixel out;
        int n = sample_count(s, t0), k = 0;
        for (; k < n && out.color.a < threshold; ++k) {
            float t = t0 + k * f_.step;
            Vec3f p = s.at(t);
            Vec3f g = gradient(p);
            const Rgba& c = f_.lut2d.lookup(filter_(p), length(g));
            if (c.a <= 0.f) continue;
            float alpha = std::min(
                c.a * enhancement_factor(shading, g, f_.max_gradient, s.to_eye), 1.f);
            accumulate(out, t, shade(shading, c.rgb(), g, s.to_eye),
                       correct_opacity(alpha, f_.step_ratio));
        }
        stats.samples += k;
        return out;
    }

    Pixel isosurface(const Segment& s, float t0, RenderStats& stats) const {
        const float iso = *f_.scene.iso.value;
        int n = sample_count(s, t0);
        float t_prev = 0.f, d_prev = 0.f;
        for (int k = 0; k < n; ++k) {
            float t = t0 + k * f_.step;
            float d = filter_(s.at(t)) - iso;
            ++stats.samples;
            if (d == 0.f) return surface(s, t);
            if (k > 0 && (d < 0.f) != (d_prev < 0.f))
                return surface(s, bisect(s, t_prev, d_prev, t, stats));
            t_prev = t, d_prev = d;
        }
        return {};
    }

    // Narrows [lo, hi], across which the field crosses the iso value, to the tolerance.
    float bisect(const Segment& s, float lo, float d_lo, float hi,
                 RenderStats& stats) const {
        const float iso = *f_.scene.iso.value;
        while (hi - lo > f_.tolerance) {
            float mid = 0.5f * (lo + hi);
            float d = filter_(s.at(mid)) - iso;
            ++stats.samples;
            if ((d < 0.f) == (d_lo < 0.f))
                lo = mid, d_lo = d;
            else
                hi = mid;
        }
        return 0.5f * (lo + hi);
    }

    Pixel surface(const Segment& s, float t) const {
        const ShadingSettings& shading = f_.scene.shading;
        Vec3f g = gradient(s.at(t));
        float alpha = std::clamp(
            enhancement_factor(shading, g, f_.max_gradient, s.to_eye), 0.f, 1.f);
        return {premultiplied(shade(shading, f_.scene.iso.color, g, s.to_eye), alpha), t};
    }

    // Front-to-back "under": what lies behind is seen through what is already in front.
    static void accumulate(Pixel& out, float t, Rgb color, float alpha) {
        if (out.color.a == 0.f) out.depth = t;
        float w = (1.f - out.color.a) * alpha;
        out.color.r += w * color.r;
        out.color.g += w * color.g;
        out.color.b += w * color.b;
        out.color.a += w;
    }

    const Frame& f_;
    Filter filter_;
};

template <typename Filter>
void render_tiles(const Frame& frame, Filter filter, Image& image,
                  const RenderOptions& options, RenderStats& total) {
    Tracer<Filter> tracer(frame, filter);
    int tiles_x = (image.width() + kTileSize - 1) / kTileSize;
    int tiles_y = (image.height() + kTileSize - 1) / kTileSize;
    int tile_count = tiles_x * tiles_y;
    std::atomic<int> next_tile{0};
    int threads = options.threads > 0
                      ? options.threads
                      : int(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::min(threads, tile_count);
    std::vector<RenderStats> per_thread(threads);
    auto work = [&](RenderStats& stats) {
        for (int tile; (tile = next_tile++) < tile_count;) {
            if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
                stats.cancelled = true;
                return;
            }
            int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
            int x1 = std::min(x0 + kTileSize, image.width());
            int y1 = std::min(y0 + kTileSize, image.height());
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    Pixel pixel = tracer.trace(x, y, stats);
                    image.at(x, y) = pixel.color;
                    if (image.has_depth()) image.depth(x, y) = pixel.depth;
                }
        }
    };
    std::vector<std::thread> workers;
    for (int t = 1; t < threads; ++t) workers.emplace_back(work, std::ref(per_thread[t]));
    work(per_thread[0]);
    for (std::thread& w : workers) w.join();
    for (const RenderStats& s : per_thread) {
        total.rays += s.rays;
        total.samples += s.samples;
        total.cancelled |= s.cancelled;
    }
}

template <typename T>
void render_with_filter(const Frame& frame, const Volume& volume, Image& image,
                        const RenderOptions& options, RenderStats& stats) {
    const T* voxels = volume.data<T>();
    switch (frame.scene.sampling.interpolation) {
        case Interpolation::Nearest:
            return render_tiles(frame, NearestFilter<T>(voxels, volume.dims()), image,
                                options, stats);
        case Interpolation::Linear:
            return render_tiles(frame, LinearFilter<T>(voxels, volume.dims()), image,
                                options, stats);
        case Interpolation::Cubic:
            return render_tiles(
                frame,
                CubicFilter<T>(voxels, volume.dims(), frame.scene.sampling.cubic_a),
                image, options, stats);
    }
}

bool mode_uses_gradients(const Scene& scene) {
    switch (scene.mode) {
        case RenderMode::Composite:
        case RenderMode::Isosurface:
            return needs_gradient(scene.shading);
        case RenderMode::TransferFunction2D:
            return true;
        default:
            return false;
    }
}

}  // namespace

Scene resolve_scene(const Scene& scene, const VolumeData& data) {
    Scene resolved = scene;
    const Volume& volume = data.volume();
    ValueRange range = volume.range();
    if (resolved.image.width <= 0 || resolved.image.height <= 0) {
        int size = default_image_size(volume.dims(), volume.spacing());
        resolved.image.width = resolved.image.height = size;
    }
    if (resolved.transfer_function.empty())
        resolved.transfer_function = transfer_function_preset("tudelft", range);
    if (resolved.transfer_function_2d.empty()) {
        float span = range.max - range.min;
        TriangleWidget widget;
        widget.base = range.min + 0.75f * span;
        widget.radius = std::max(0.25f * span, 1e-6f);
        widget.opacity = 0.3f;
        resolved.transfer_function_2d = TransferFunction2D({widget});
    }
    if (!resolved.iso.value) resolved.iso.value = 0.5f * (range.min + range.max);
    return resolved;
}

Image render(const VolumeData& data, const Scene& input, const RenderOptions& options,
             RenderStats* stats_out) {
    auto start = std::chrono::steady_clock::now();
    const Scene scene = resolve_scene(input, data);
    const Volume& volume = data.volume();
    Vec3f spacing = volume.spacing();
    Vec3f extent = Vec3f(volume.dims() - Vec3i(1, 1, 1)) * spacing;
    float reference_step = min_component(spacing);

    IndexBox box{{0.f, 0.f, 0.f}, Vec3f(volume.dims() - Vec3i(1, 1, 1))};
    if (options.brick)
        box = {max(box.lo, options.brick->lo), min(box.hi, options.brick->hi)};

    Frame frame{scene,
                Camera(scene.view, extent, scene.image.width, scene.image.height),
                Vec3f(1.f, 1.f, 1.f) / spacing,
                box,
                scene.sampling.step * reference_step,
                scene.sampling.step,
                scene.iso.tolerance * reference_step,
                volume.range()};
    if (mode_uses_gradients(scene)) {
        frame.gradients = &data.gradients();
        frame.max_gradient = frame.gradients->max_magnitude();
    }
    if (scene.mode == RenderMode::TransferFunction2D)
        frame.lut2d = LookupTable2D(scene.transfer_function_2d, frame.range.min,
                                    frame.range.max, frame.max_gradient);
    else
        frame.lut = LookupTable1D(scene.transfer_function, frame.range.min,
                                  frame.range.max, scene.sampling.step);

    Image image(scene.image.width, scene.image.height, options.depth);
    RenderStats stats;
    visit_voxel_type(volume.type(), [&](auto tag) {
        render_with_filter<decltype(tag)>(frame, volume, image, options, stats);
    });
    stats.milliseconds = std::chrono::duration<double, std::milli>(
                             std::chrono::steady_clock::now() - start)
                             .count();
    if (stats_out) *stats_out = stats;
    return image;
}

}  // namespace volvis
