// Maximum intensity projection: per ray the brightest value, at the first sample that
// reaches it, in grey over the volume's range or through the transfer function.
#include "volvis/render/integrators/integrators.h"
#include "volvis/render/ray_integrator.h"
#include "volvis/render/tile_renderer.h"
#include "volvis/util/force_inline.h"

namespace volvis {

namespace {

// What a MIP packet leaves for the next one in its row of a tile: per lane, where on
// its ray its maximum lies.
struct MipRowState {
    int x1 = -1, y0 = -1;  // the packet's end along x and its first row
    simd::Float t_best{};
    simd::Mask hit{};  // lanes whose ray met the volume
};

template <typename Filter>
class MipIntegrator : public RayIntegrator<Filter> {
    using Base = RayIntegrator<Filter>;
    using Base::brick_at;
    using Base::f_;
    using Base::filter_;
    using Base::first_sample;
    using Base::intervals;
    using Base::kPrefetchAhead;
    using Base::map_value;
    using Base::next_brick_sample;
    using Base::prefetch;
    using Base::sample;
    using Base::sample_at;
    using Base::sample_count;

  public:
    using RowState = MipRowState;
    using Base::Base;

    bool uses_packets() const { return this->packets(); }

    // The reference for the packets: front to back, the brightest sample, the first
    // that reaches it, stepping over the bricks that cannot hold a brighter one and
    // stopping at the volume's maximum. The samples on the grid t = k step miss the
    // faces where the ray enters and leaves, where a ramp's maximum lies: the ray
    // samples those too, the entry before the grid, the exit after it.
    Pixel trace(const Segment& s, int px, int py, RenderStats& stats) const {
        const float t0 = first_sample(s, px, py);
        int n = sample_count(s, t0);
        float best = -kInfinity, t_best = s.t_enter;
        if (s.entry_face) best = filter_(s.at(s.t_enter)), ++stats.samples;
        BrickIntervals bricks = intervals(s, t0, n);
        for (BrickInterval b; best < f_.range.max && bricks.next(b);) {
            if (!(f_.bricks->brick_max[std::size_t(b.brick)] > best)) continue;
            for (int k = b.k_begin; k < b.k_end; ++k) {
                const float t = t0 + float(k) * f_.step;
                float v = filter_(s.at(t));
                if (v > best) best = v, t_best = t;
            }
            stats.samples += std::uint64_t(b.k_end - b.k_begin);
        }
        if (s.exit_face && best < f_.range.max) {
            float v = filter_(s.at(s.t_exit));
            ++stats.samples;
            if (v > best) best = v, t_best = s.t_exit;
        }
        // A part's ray with no sample of its own.
        if (best == -kInfinity) return {};
        return {maximum(best), t_best};
    }

    // MIP of Count packets at once, front to back, until each lane reaches the volume's
    // maximum; each turn takes one step (a brick test and a hop, or a run of samples) of
    // each packet still open, so that one packet's loads overlap the other's waits. A
    // packet steps over the bricks whose maximum none of its open lanes can exceed, or
    // that lie below a lane's lower bound (mip_bound()): such a brick can neither hold
    // the ray's maximum nor reach it first, so the result is that of the sweep without
    // the bound. The entry and exit faces are sampled as in trace(). The packet's
    // pixels are [x0, x1) x [y0, ...); it leaves the depths of its maxima in `left` for
    // the next packet of the row.
    template <int Count>
    void trace_packets(const Packet* p, int x0, const int* y0, int x1, RowState* left,
                       Pixel* const* out, RenderStats& stats) const {
        using namespace simd;
        struct Ray {
            Float best, t_best;
            Int taken;
            Float bound;
            int k;
            bool busy;
        };
        Ray m[Count];
        for (int i = 0; i < Count; ++i) {
            m[i].taken = splat(0);
            m[i].bound = mip_bound(p[i], x0, y0[i], left[i], m[i].taken);
            // An entry sample in a brick below the bound is neither the maximum nor the
            // first to reach it. (The tests are skipped where no lane could pass them,
            // as in the packets of the image's empty border.)
            Mask entry = p[i].entry_face;
            if (any(entry)) entry &= brick_max_at(p[i], p[i].t_enter) >= m[i].bound;
            m[i].best = splat(-kInfinity);
            if (any(entry))
                m[i].best = select(
                    entry, face_sample(p[i], p[i].t_enter, entry, m[i].taken), m[i].best);
            m[i].t_best = p[i].t_enter;
            m[i].k = 0, m[i].busy = true;
        }
        const Float top = splat(f_.range.max);
        auto step = [&](const Packet& p, Ray& m) VOLVIS_FORCE_INLINE {
            if (m.k >= p.n_max) return false;
            const int k = m.k;
            const Mask unfinished = m.best < top;
            const Mask open = p.takes(k) & unfinished, tested = open | p.starts_after(k);
            if (none(tested)) return false;
            PacketSample s = sample_at(p, k);
            PacketBrick brick = brick_at(s);
            Float brick_max = gather_lanes(f_.bricks->brick_max.data(), brick.index);
            Mask brighter = tested & (brick_max > m.best) & (brick_max >= m.bound);
            if (none(open & brighter)) {
                // Up to the first lane that starts later in a brighter brick.
                m.k = std::min(next_brick_sample(p, k, tested & ~brighter, s, brick,
                                                 dim_radius(max(m.best, m.bound), brick)),
                               p.first_start(brighter));
                return true;
            }
            // A few samples per brick test, reconstructed before any is compared so that
            // their loads overlap. The later ones may lie in the next brick: they are
            // samples of the ray like any other.
            const int run = std::min(kMipRun, p.n_max - k);
            prefetch(p, k + kPrefetchAhead);
            Float v[kMipRun];
            PacketSample at[kMipRun];
            for (int u = 0; u < run; ++u) {
                at[u] = u == 0 ? s : sample_at(p, k + u);
                v[u] = sample(at[u].x, at[u].y, at[u].z, p.takes(k + u) & unfinished);
            }
            for (int u = 0; u < run; ++u) {
                Mask lanes = p.takes(k + u) & unfinished;
                // The maximum so far, and the first sample that reached it.
                Mask better = lanes & (v[u] > m.best);
                m.best = select(better, v[u], m.best);
                m.t_best = select(better, at[u].t, m.t_best);
                m.taken -= lanes;  // a set lane is -1
            }
            m.k = k + run;
            return true;
        };
        take_turns<Count>(p, m, step);
        for (int i = 0; i < Count; ++i) {
            Mask exit = p[i].exit_face & (m[i].best < top);
            if (any(exit)) exit &= brick_max_at(p[i], p[i].t_exit) > m[i].best;
            if (any(exit)) {
                const Float v = face_sample(p[i], p[i].t_exit, exit, m[i].taken);
                const Mask better = exit & (v > m[i].best);
                m[i].best = select(better, v, m[i].best);
                m[i].t_best = select(better, p[i].t_exit, m[i].t_best);
            }
            const Mask sampled = m[i].best > splat(-kInfinity);
            left[i] = {x1, y0[i], m[i].t_best, sampled};
            for (int lane = 0; lane < kLanes; ++lane) {
                stats.samples += std::uint64_t(m[i].taken[lane]);
                if (sampled[lane])
                    out[i][lane] = {maximum(m[i].best[lane]), m[i].t_best[lane]};
            }
        }
    }

  private:
    // The sample at t of the lanes `lanes`, counted in `taken`.
    simd::Float face_sample(const Packet& p, simd::Float t, simd::Mask lanes,
                            simd::Int& taken) const {
        simd::Float x, y, z;
        p.position(t, x, y, z);
        taken -= lanes;  // a set lane is -1
        return sample(x, y, z, lanes);
    }

    // The largest value a sample at t can reconstruct to: its brick's maximum.
    simd::Float brick_max_at(const Packet& p, simd::Float t) const {
        PacketSample s;
        s.t = t;
        p.position(t, s.x, s.y, s.z);
        return simd::gather_lanes(f_.bricks->brick_max.data(), brick_at(s).index);
    }

    // The pixel of a ray whose maximum is `best`: its colour, or with Frame::mip_values
    // the maximum itself.
    Rgba maximum(float best) const {
        if (f_.mip_values) return {best, 0.f, 0.f, 1.f};
        return map_value(best, f_.scene.mip.use_transfer_function);
    }

    // Samples per brick test in trace_packets(): enough that their loads overlap, few
    // enough that a brick test comes soon after the maximum rises.
    static constexpr int kMipRun = simd::kLanes == 8 ? 4 : 8;

    // For MIP lanes that gain nothing from a brick whose maximum lies below `lowest`
    // (their maximum so far, or their bound), in their brick: the radius of the cube of
    // bricks around it that they can step over, by the highest level at or below it.
    simd::Float dim_radius(simd::Float lowest, const PacketBrick& brick) const {
        using namespace simd;
        const BrickClassification& c = *f_.bricks;
        const int last = BrickClassification::kMipLevels - 1;
        if (!(c.level_width > 0.f)) return splat(0.f);  // a constant volume
        Int level =
            to_int(min(max((lowest - c.level_min) * (1.f / c.level_width), splat(0.f)),
                       splat(float(last))));
        // One level lower where rounding put the level's threshold above `lowest`.
        level += select(c.level_threshold(to_float(level)) > lowest, splat(-1), splat(0));
        level = max(level, splat(0));
        Float distance =
            gather_lanes(c.reaching_distance.data(),
                         level * std::int32_t(c.brick_max.size()) + brick.index);
        return max(distance - 1.f, splat(0.f));
    }

    // A lower bound on each lane's maximum: one sample of its own ray, the one nearest to
    // where the packet to its left in the row found the maximum of the pixel beside it
    // (neighbouring rays mostly meet their brightest structure at the same depth), or
    // the middle sample where that packet was not traced or its ray missed the volume.
    simd::Float mip_bound(const Packet& p, int x0, int y0, const RowState& left,
                          simd::Int& taken) const {
        using namespace simd;
        Float k = to_float(p.n / 2);
        if (left.x1 == x0 && left.y0 == y0) {
            // Lane i takes the last column of the row of i in the packet to its left.
            auto beside = [](auto v) { return shuffle_by<last_in_row>(v, v); };
            Float t = beside(left.t_best);
            Mask known = beside(left.hit);
            Float near = min(
                max(to_float(to_int((t - p.t0) * (1.f / f_.step) + 0.5f)), splat(0.f)),
                to_float(p.n - 1));
            k = select(known, near, k);
        }
        const Mask hit = p.n > 0;
        if (none(hit)) return splat(-kInfinity);
        Float x, y, z;
        p.position(p.t0 + k * f_.step, x, y, z);
        taken -= hit;
        return select(hit, sample(x, y, z, hit), splat(-kInfinity));
    }
};

}  // namespace

void render_mip(const Frame& frame, const Volume& volume, Image& image,
                const RenderOptions& options, RenderStats& stats) {
    render_with_filter<MipIntegrator>(frame, volume, image, options, stats);
}

}  // namespace volvis
