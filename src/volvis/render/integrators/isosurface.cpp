// Isosurfaces: per ray the first crossing of the iso value, found by stepping and refined
// by bisection, shaded with the iso colour. Where a cut (clipping plane, crop box) passes
// through the inside of the surface, the ray shows the cut face as a cap.
#include <optional>

#include "volvis/render/integrators/integrators.h"
#include "volvis/render/lighting_volume.h"
#include "volvis/render/ray_integrator.h"
#include "volvis/render/tile_renderer.h"
#include "volvis/util/force_inline.h"

namespace volvis {

namespace {

template <typename Filter>
class IsosurfaceIntegrator : public RayIntegrator<Filter> {
    using Base = RayIntegrator<Filter>;
    using Base::brick_at;
    using Base::f_;
    using Base::filter_;
    using Base::first_sample;
    using Base::gradient;
    using Base::intervals;
    using Base::kPrefetchAhead;
    using Base::next_brick_sample;
    using Base::prefetch;
    using Base::sample;
    using Base::sample_at;
    using Base::sample_count;
    using Base::shades_packets;
    using typename Base::Offsets;

  public:
    using RowState = NoRowState;
    using Base::Base;

    // Cut faces are found ray by ray (trace()).
    bool uses_packets() const { return this->packets() && !f_.scene.clip.active(); }

    Pixel trace(const Segment& s, int px, int py, RenderStats& stats) const {
        const float iso = *f_.scene.iso.value;
        if (std::optional<Pixel> cap = cut_cap(s, iso, stats)) return *cap;
        const float t0 = first_sample(s, px, py);
        float t_prev = 0.f, d_prev = 0.f;
        bool started = false;  // whether t_prev, d_prev hold a sample
        std::optional<float> hit;
        BrickIntervals bricks = intervals(s, t0, sample_count(s, t0));
        auto march = [&] {
            for (BrickInterval b; bricks.next(b);) {
                // A brick wholly on one side of the iso value, the side the ray is
                // already on, holds no crossing: only the sign of its last sample
                // matters.
                int side = f_.bricks->iso_side[std::size_t(b.brick)];
                if (side != 0 && (!started || (d_prev < 0.f) == (side < 0))) {
                    started = true;
                    t_prev = t0 + (b.k_end - 1) * f_.step, d_prev = float(side);
                    continue;
                }
                for (int k = b.k_begin; k < b.k_end; ++k) {
                    float t = t0 + k * f_.step;
                    float d = filter_(s.at(t)) - iso;
                    ++stats.samples;
                    if (d == 0.f) {
                        hit = t;
                        return;
                    }
                    if (started && (d < 0.f) != (d_prev < 0.f)) {
                        hit = bisect(s, t_prev, d_prev, t, stats);
                        return;
                    }
                    started = true;
                    t_prev = t, d_prev = d;
                }
            }
        };
        march();
        return hit ? surface(s, *hit) : Pixel{};
    }

    // The first crossing of the iso value in each lane of Count packets, refined by
    // bisection of all found lanes at once; each turn takes one step (a brick test and
    // a hop, or a sample) of each packet still searching. A lane steps over a brick
    // wholly on the side of the iso value that it is already on, as in trace().
    template <int Count>
    void trace_packets(const Packet* p, int, const int*, int, RowState*,
                       Pixel* const* out, RenderStats& stats) const {
        if (this->prefetches())
            isosurface_packets<Count, true>(p, out, stats);
        else
            isosurface_packets<Count, false>(p, out, stats);
    }

  private:
    // Where the ray enters through a cut face at a point inside the surface (at or
    // above the iso value, as dense matter in CT is), the cap there: shaded with the
    // face's normal where cut faces are flat, else as the surface is, from the gradient.
    std::optional<Pixel> cut_cap(const Segment& s, float iso, RenderStats& stats) const {
        // A part's ray that enters through a face it shares with another part does not
        // enter through the cut here.
        if (s.cut_normal == Vec3f{} || !s.entry_face) return std::nullopt;
        ++stats.samples;
        if (!(filter_(s.at(s.t_enter)) >= iso)) return std::nullopt;
        const ShadingSettings& shading = f_.scene.shading;
        if (!f_.scene.clip.flat_faces || !needs_gradient(shading))
            return surface(s, s.t_enter);
        return Pixel{premultiplied(shade(shading, f_.scene.iso.color, s.cut_normal, 0.f,
                                         s.to_eye, this->to_light_),
                                   1.f),
                     s.t_enter};
    }

    template <int Count, bool kPrefetches>
    [[gnu::noinline]] void isosurface_packets(const Packet* packets, Pixel* const* out,
                                              RenderStats& stats) const {
        using namespace simd;
        const float iso = *f_.scene.iso.value;
        struct Ray {
            Float t_prev = splat(0.f), d_prev = splat(0.f);
            Mask started = splat(0), found = splat(0);
            // A found lane's crossing lies in [lo, hi] (lo == hi where a sample hit it).
            Float lo = splat(0.f), d_lo = splat(0.f), hi = splat(0.f);
            Int taken = splat(0);
            int k = 0;
            bool busy = true;
        };
        Ray rays[Count];
        const bool cells_tell = !f_.bricks->cells.empty();
        auto step = [&](const Packet& p, Ray& r) VOLVIS_FORCE_INLINE {
            const int k = r.k;
            if (k >= p.n_max) return false;
            const Mask open = p.takes(k) & ~r.found, later = p.starts_after(k);
            if (none(open)) {
                r.k = p.first_start(later);
                return true;
            }
            PacketSample s = sample_at(p, k);
            PacketBrick brick = brick_at(s);
            Float side = gather_lanes(f_.bricks->iso_side.data(), brick.index);
            Mask same_side =
                (side != 0.f) & (~r.started | ((r.d_prev < 0.f) == (side < 0.f)));
            const Mask tested = open | later, searching = tested & ~same_side;
            if (none(open & searching)) {
                // Every open lane is in a brick on its side, which is the brick's side;
                // up to the first lane that starts later in a brick that is not.
                Float distance =
                    select(side < 0.f,
                           gather_lanes(f_.bricks->below_distance.data(), brick.index),
                           gather_lanes(f_.bricks->above_distance.data(), brick.index));
                const Mask skipping = tested & ~searching;
                const int next =
                    std::min(next_brick_sample(p, k, skipping, s, brick, distance - 1.f),
                             p.first_start(searching));
                // The lanes whose samples up to next lie in their bricks.
                const Mask stepped = skipping & (p.k0 < next);
                r.t_prev = select(
                    stepped, p.t0 + (float(next - 1) - p.k0_steps) * f_.step, r.t_prev);
                r.d_prev = select(stepped, side, r.d_prev);
                r.started |= stepped;
                r.k = next;
                return true;
            }
            // Where no open lane's brick or cell can reach the iso value, their signs
            // are those of their bricks' or cells' sides, and the sign is all that the
            // search and the bisection ask of a sample.
            Float d;
            Mask spanned = side == 0.f, below = side < 0.f;
            if (cells_tell) {
                const Int code = this->template cell_code<2>(s, f_.bricks->cells.data());
                below |= spanned & ((code & BrickClassification::kIsoBelow) != 0);
                spanned &= (code & BrickClassification::kIsoSpanned) != 0;
            }
            if (none(open & spanned)) {
                d = select(below, splat(-1.f), splat(1.f));
            } else {
                if constexpr (kPrefetches) prefetch(p, k + kPrefetchAhead);
                d = sample(s.x, s.y, s.z, open) - iso;
                r.taken -= open;
            }
            Mask exact = open & (d == 0.f);
            Mask crossed = open & r.started & ((d < 0.f) != (r.d_prev < 0.f)) & ~exact;
            r.lo = select(exact, s.t, select(crossed, r.t_prev, r.lo));
            r.d_lo = select(crossed, r.d_prev, r.d_lo);
            r.hi = select(exact | crossed, s.t, r.hi);
            r.found |= exact | crossed;
            r.started |= open;
            r.t_prev = select(open, s.t, r.t_prev);
            r.d_prev = select(open, d, r.d_prev);
            r.k = k + 1;
            return true;
        };
        take_turns<Count>(packets, rays, step);
        for (int i = 0; i < Count; ++i) {
            Ray& r = rays[i];
            if (any(r.found)) {
                Float hit = bisect(packets[i], r.found, r.lo, r.d_lo, r.hi, r.taken);
                surface(packets[i], r.found, hit, out[i]);
            }
            for (int lane = 0; lane < kLanes; ++lane)
                stats.samples += std::uint64_t(r.taken[lane]);
        }
    }

    // bisect() for the `found` lanes of a packet at once, each lane taking the steps it
    // takes alone; the bisection samples are counted in `taken`. Where lo == hi (a
    // sample hit the iso value) that is the result.
    simd::Float bisect(const Packet& p, simd::Mask found, simd::Float lo,
                       simd::Float d_lo, simd::Float hi, simd::Int& taken) const {
        using namespace simd;
        const float iso = *f_.scene.iso.value;
        for (;;) {
            Mask active = found & (hi - lo > f_.tolerance);
            if (none(active)) break;
            Float mid = 0.5f * (lo + hi), x, y, z;
            p.position(mid, x, y, z);
            Float d = sample(x, y, z, active) - iso;
            taken -= active;
            Mask below = active & ((d < 0.f) == (d_lo < 0.f));
            lo = select(below, mid, lo), d_lo = select(below, d, d_lo);
            hi = select(active & ~below, mid, hi);
        }
        return 0.5f * (lo + hi);
    }

    // surface() for the `found` lanes of a packet, hit at `t`: shaded as a packet where
    // shades_packets() holds, else lane by lane.
    void surface(const Packet& p, simd::Mask found, simd::Float t, Pixel out[]) const {
        using namespace simd;
        const ShadingSettings& shading = f_.scene.shading;
        if (!needs_gradient(shading) || !shades_packets()) {
            for (int lane = 0; lane < kLanes; ++lane)
                if (found[lane]) out[lane] = surface(p.segment(lane), t[lane]);
            return;
        }
        Float x, y, z;
        p.position(t, x, y, z);
        const Rgb base = f_.scene.iso.color;
        simd::Vec3 color{splat(base.r), splat(base.g), splat(base.b)};
        shade(shading, color,
              f_.gradients->template interpolate<Offsets>(filter_.data(), x, y, z, found),
              f_.max_gradient, p.to_eye, this->to_light_);
        if (f_.lighting) {
            const Float lit = f_.lighting->factor(x, y, z);
            color = {color.x * lit, color.y * lit, color.z * lit};
        }
        for (int lane = 0; lane < kLanes; ++lane)
            if (found[lane])
                out[lane] = {{color.x[lane], color.y[lane], color.z[lane], 1.f}, t[lane]};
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
        const Vec3f p = s.at(t);
        auto lit = [&](Rgb color) {
            return f_.lighting ? f_.lighting->lit(color, p) : color;
        };
        if (!needs_gradient(shading))
            return {premultiplied(lit(f_.scene.iso.color), 1.f), t};
        Vec3f g = gradient(p);
        float alpha = std::clamp(
            enhancement_factor(shading, g, f_.max_gradient, s.to_eye), 0.f, 1.f);
        return {premultiplied(lit(shade(shading, f_.scene.iso.color, g, f_.max_gradient,
                                        s.to_eye, this->to_light_)),
                              alpha),
                t};
    }
};

}  // namespace

void render_isosurface(const Frame& frame, const Volume& volume, Image& image,
                       const RenderOptions& options, RenderStats& stats) {
    render_with_filter<IsosurfaceIntegrator>(frame, volume, image, options, stats);
}

}  // namespace volvis
