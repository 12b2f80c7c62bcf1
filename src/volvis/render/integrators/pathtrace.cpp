// Path tracing (RenderMode::PathTrace): the 1D transfer function makes the volume a
// participating medium, whose extinction at a sample is sigma_t = -ln(1 - opacity) per
// reference step (one voxel of the smallest spacing) and whose single-scattering albedo
// is the sample's colour. Each sample of a pixel follows the pixel's ray to its first
// collision by delta tracking (Woodcock tracking); there the medium scatters the key
// light, seen through the medium by a shadow ray, and the uniform environment, from a
// direction drawn from the Henyey-Greenstein phase function, both shadowed by ratio
// tracking. A sample that no collision stops shows the background: its colour is the
// light scattered to the eye (premultiplied, opacity 1) or nothing (opacity 0), so that
// the mean over samples is the scattered light over 1 - transmittance, the background
// seen through the transmittance, as compositing's images are. Only single scattering:
// the light scattered at the collision is not followed further.
//
// Free paths are drawn against a majorant per brick of the MinMaxGrid: the largest
// extinction of the table entries that the brick's range maps to, zero in bricks the
// transfer function leaves clear, which the tracking steps over. The bricks are walked
// as BrickIntervals of samples one reference step apart, each interval standing for the
// stretch of ray from its first sample to the next interval's: that stretch lies within
// one cell of the brick, which the brick's range covers.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "volvis/render/integrators/integrators.h"
#include "volvis/render/phase_function.h"
#include "volvis/render/ray_integrator.h"
#include "volvis/render/tile_renderer.h"
#include "volvis/util/random.h"

namespace volvis {

namespace {

// Opacities are capped below 1 so that extinction stays finite: -ln(1e-6), 13.8 per
// reference step, lets through a millionth of the light per step.
constexpr float kMaxOpacity = 1.f - 1e-6f;
// Ratio tracking plays Russian roulette with transmittance below this.
constexpr float kRouletteTransmittance = 0.1f;

// The extinction per world unit of a table entry's opacity (per reference step).
float extinction(float opacity, float reference_step) {
    return -std::log1p(-std::min(opacity, kMaxOpacity)) / reference_step;
}

template <typename Filter>
class PathTraceIntegrator : public RayIntegrator<Filter> {
    using Base = RayIntegrator<Filter>;
    using Base::f_;
    using Base::filter_;

  public:
    using RowState = NoRowState;

    PathTraceIntegrator(const Frame& frame, Filter filter)
        : Base(frame, filter),
          reference_step_(frame.step / frame.step_ratio),
          extinctions_(LookupTable1D::kSize) {
        for (int i = 0; i < LookupTable1D::kSize; ++i)
            extinctions_[std::size_t(i)] =
                extinction(frame.lut.entry(i).a, reference_step_);
        majorants_ = brick_majorants();
    }

    // A pixel whose ray misses the volume keeps the sums it had.
    Pixel start_pixel(int px, int py) const {
        return {f_.sums_before ? f_.sums_before->at(px, py) : Rgba{}, kInfinity};
    }

    Pixel trace(const Segment& s, int px, int py, RenderStats& stats) const {
        Pixel out = start_pixel(px, py);
        const auto pixel = std::uint64_t(std::uint32_t(py)) << 32 | std::uint32_t(px);
        for (int i = f_.first_sample; i < f_.first_sample + f_.sample_count; ++i) {
            Random random(std::uint64_t(f_.scene.pathtrace.seed), pixel,
                          std::uint64_t(i));
            const Rgba sample = trace_sample(s, random, stats);
            out.color.r += sample.r, out.color.g += sample.g, out.color.b += sample.b;
            out.color.a += sample.a;
        }
        return out;
    }

  private:
    // One sample of the light that reaches the eye along s: premultiplied colour and
    // opacity 1 where it collides, transparent where it leaves the volume.
    Rgba trace_sample(const Segment& s, Random& random, RenderStats& stats) const {
        // Set by collide() when it returns true (initialised for the compiler's sake).
        float t = 0.f;
        int entry = 0;
        if (!collide(s, random, t, entry, stats)) return {};
        const PathTraceSettings& settings = f_.scene.pathtrace;
        const Vec3f at = s.origin + s.direction * t;  // the whole volume's index space
        float radiance = 0.f;
        if (settings.light_intensity > 0.f) {
            // The key light travels along -to_light, and on to the eye after scattering.
            const float phase =
                henyey_greenstein(dot(-this->to_light_, s.to_eye), settings.anisotropy);
            radiance += settings.light_intensity * phase *
                        transmittance(at, this->to_light_, random, stats);
        }
        if (settings.environment_intensity > 0.f) {
            // A direction of travel before scattering with the phase function's density,
            // which the estimate divides by.
            const float u1 = random.uniform(), u2 = random.uniform();
            const Vec3f before =
                sample_henyey_greenstein(s.to_eye, settings.anisotropy, u1, u2);
            radiance += settings.environment_intensity *
                        transmittance(at, -before, random, stats);
        }
        const Rgb albedo = f_.lut.entry(entry).rgb();
        return {albedo.r * radiance, albedo.g * radiance, albedo.b * radiance, 1.f};
    }

    // The extinction at index-space position p and its table entry.
    float extinction_at(Vec3f p, int& entry) const {
        entry = f_.lut.index(filter_(p));
        return extinctions_[std::size_t(entry)];
    }

    // Walks the tentative collisions along s against the bricks' majorants, front to
    // back: `collision(t, extinction, majorant, entry)` is called at each and returns
    // false to stop the walk. Returns false if it stopped.
    template <typename Collision>
    bool track(const Segment& s, Random& random, RenderStats& stats,
               const Collision& collision) const {
        const float step = reference_step_;
        const int n = s.t_enter > s.t_exit ? 0 : int((s.t_exit - s.t_enter) / step) + 1;
        BrickIntervals bricks(*f_.grid, s, s.t_enter, n, step);
        std::uint64_t taken = 0;
        bool walked = true;
        for (BrickInterval b; walked && bricks.next(b);) {
            const float majorant = majorants_[std::size_t(b.brick)];
            if (majorant <= 0.f) continue;
            const float end = std::min(s.t_exit, s.t_enter + float(b.k_end) * step);
            // Free paths are memoryless: each brick draws afresh from its start.
            float t = s.t_enter + float(b.k_begin) * step;
            while (true) {
                t -= std::log1p(-random.uniform()) / majorant;
                if (t >= end) break;
                ++taken;
                int entry;
                const float sigma = extinction_at(s.at(t), entry);
                if (!collision(t, sigma, majorant, entry)) {
                    walked = false;
                    break;
                }
            }
        }
        stats.samples += taken;
        return walked;
    }

    // Delta tracking: the first real collision along s, at t with table entry `entry`,
    // or false if the ray leaves the volume first.
    bool collide(const Segment& s, Random& random, float& t, int& entry,
                 RenderStats& stats) const {
        return !track(s, random, stats,
                      [&](float at, float sigma, float majorant, int i) {
                          if (random.uniform() * majorant >= sigma)
                              return true;  // a null collision
                          t = at, entry = i;
                          return false;
                      });
    }

    // Ratio tracking (Novák et al. 2014): an unbiased estimate of the transmittance from
    // index-space position `from` along the world direction `to_light` (unit length) to
    // where the ray leaves the volume or the cuts.
    float transmittance(Vec3f from, Vec3f to_light, Random& random,
                        RenderStats& stats) const {
        const Vec3f direction = to_light * f_.inv_spacing;
        float t_enter, t_exit;  // t_enter starts at 0: `from` lies in the box
        if (!intersect_box(from, direction, f_.box.lo, f_.box.hi, t_enter, t_exit))
            return 1.f;
        if (!this->clip(from, direction, t_enter, t_exit)) return 1.f;
        const Segment s{from, direction, -to_light, t_enter, t_exit};
        float transmitted = 1.f;
        track(s, random, stats, [&](float, float sigma, float majorant, int) {
            transmitted *= std::max(0.f, 1.f - sigma / majorant);
            if (transmitted >= kRouletteTransmittance) return true;
            if (random.uniform() >= 0.5f) {
                transmitted = 0.f;
                return false;
            }
            transmitted *= 2.f;
            return true;
        });
        return transmitted;
    }

    // Per brick, the largest extinction of the table entries its range maps to: the
    // largest opacity over a span of entries as the larger of two overlapping spans of
    // a power of two entries each (a sparse table).
    std::vector<float> brick_majorants() const {
        const int size = LookupTable1D::kSize;
        std::vector<std::vector<float>> largest{extinctions_};
        for (int width = 1; 2 * width <= size; width *= 2) {
            const std::vector<float>& last = largest.back();
            std::vector<float> next(std::size_t(size - 2 * width + 1));
            for (std::size_t i = 0; i < next.size(); ++i)
                next[i] = std::max(last[i], last[i + std::size_t(width)]);
            largest.push_back(std::move(next));
        }
        const MinMaxGrid& grid = *f_.grid;
        std::vector<float> majorants(std::size_t(grid.brick_count()));
        for (int b = 0; b < grid.brick_count(); ++b) {
            const EntrySpan e = f_.lut.entries(grid.range(b));
            const int count = e.last - e.first + 1;
            const int level = std::bit_width(unsigned(count)) - 1;
            const std::vector<float>& spans = largest[std::size_t(level)];
            majorants[std::size_t(b)] =
                std::max(spans[std::size_t(e.first)],
                         spans[std::size_t(e.last + 1 - (1 << level))]);
        }
        return majorants;
    }

    float reference_step_;            // world units
    std::vector<float> extinctions_;  // per table entry, per world unit
    std::vector<float> majorants_;    // per brick of the frame's grid
};

}  // namespace

void render_path_trace(const Frame& frame, const Volume& volume, Image& sums,
                       const RenderOptions& options, RenderStats& stats) {
    render_with_filter<PathTraceIntegrator>(frame, volume, sums, options, stats);
}

}  // namespace volvis
