// Compositing through a 1D transfer function: front to back, each sample's colour and
// opacity from the table, shaded (Phong, Gooch) where kUsesGradient, with opacity
// corrected for the step, until the ray's opacity reaches the early-termination
// threshold. Pre-integrated (LookupTable1D::preintegrated()), a sample's colour and
// opacity are those of the segment from the sample before it.
#include "volvis/render/integrators/integrators.h"
#include "volvis/render/lighting_volume.h"
#include "volvis/render/ray_integrator.h"
#include "volvis/render/tile_renderer.h"
#include "volvis/util/force_inline.h"

namespace volvis {

namespace {

template <typename Filter, bool kUsesGradient>
class CompositeIntegrator : public RayIntegrator<Filter> {
    using Base = RayIntegrator<Filter>;
    using Base::accumulate;
    using Base::brick_at;
    using Base::f_;
    using Base::filter_;
    using Base::first_sample;
    using Base::flat_normal;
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

    // Flat cut faces are traced ray by ray (trace()).
    bool uses_packets() const {
        return this->packets() && !(kUsesGradient && this->flat_cut_faces());
    }

    Pixel trace(const Segment& s, int px, int py, RenderStats& stats) const {
        const float t0 = first_sample(s, px, py);
        float threshold = f_.scene.sampling.early_termination;
        Pixel out = this->start_pixel(px, py);
        std::uint64_t taken = 0;
        BrickIntervals bricks = intervals(s, t0, sample_count(s, t0));
        const bool preintegrated = f_.lut.preintegrated();
        // The segment table position of the last sample taken, and its step.
        float last_position = 0.f;
        int last_k = -2;
        auto march = [&] {
            for (BrickInterval b; bricks.next(b);) {
                int k_end = b.k_end;
                if (!f_.bricks->visible[std::size_t(b.brick)]) {
                    // A segment from the sample before, in a visible brick, ends at the
                    // brick's first: that one is integrated. The segments between its
                    // samples run through the brick's values, which are all clear.
                    if (!preintegrated || b.k_begin != last_k + 1) continue;
                    k_end = std::min(b.k_begin + 1, b.k_end);
                }
                for (int k = b.k_begin; k < k_end; ++k) {
                    if (out.color.a >= threshold) return;
                    ++taken;
                    float t = t0 + k * f_.step;
                    Vec3f p = s.at(t);
                    float value = filter_(p);
                    // The colour, and the opacity per reference step that
                    // shade_sample() reads where it modulates opacity.
                    Rgba entry;
                    float alpha;
                    Vec3f shaded_at = p;
                    if (preintegrated) {
                        const PreintegrationTable& segments = f_.lut.segments();
                        const float back = segments.position(value);
                        // Whether the segment starts where the ray enters: it has
                        // no length, and is its sample.
                        bool from_entry = false;
                        float front = last_position;
                        if (k != last_k + 1) {
                            from_entry = starts_at_entry(s, t, k);
                            front = from_entry ? back : front_position(s, t, taken);
                        }
                        last_position = back, last_k = k;
                        entry = segments.at(front, back);
                        alpha = entry.a;
                        if (alpha <= 0.f) continue;
                        if (enhances()) entry.a = reference_opacity(alpha);
                        // The segment's colour is its mean: shaded at its middle (the
                        // back sample would shift the lighting half a step along the
                        // ray).
                        if (kUsesGradient && !from_entry)
                            shaded_at = s.at(t - 0.5f * f_.step);
                    } else {
                        const int i = f_.lut.index(value);
                        alpha = f_.lut.corrected_alpha(i);
                        if (alpha <= 0.f) continue;
                        entry = f_.lut.entry(i);
                    }
                    Rgb color = entry.rgb();
                    if constexpr (kUsesGradient)
                        shade_sample(shaded_at, entry, s.to_eye, color, alpha,
                                     flat_normal(s, k));
                    if (f_.lighting) color = f_.lighting->lit(color, p);
                    accumulate(out, t, color, alpha);
                }
            }
        };
        march();
        stats.samples += taken;
        return out;
    }

    // Front-to-back compositing of a packet. Where no open lane lies in a brick that the
    // transfer function leaves visible, the packet steps out of the clear cube of bricks
    // around them. It tests the bricks only after a pair of samples that composited
    // nothing: within matter the test would find a visible brick, and evaluating a
    // sample that a brick makes transparent composites nothing. It takes two samples at
    // a time: their reconstructions do not depend on each other, so the latencies of
    // their loads overlap; the second is composited behind the first.
    template <int Count>
    void trace_packets(const Packet* p, int x0, const int* y0, int, RowState*,
                       Pixel* const* out, RenderStats& stats) const {
        if (f_.lut.preintegrated())
            composite_packets<Count, true>(p, x0, y0, out, stats);
        else
            composite_packets<Count, false>(p, x0, y0, out, stats);
    }

  private:
    // Whether the segment that ends at sample k, at t, starts where the ray enters the
    // volume or a cut: a step before it lies in front of the entry. A part's ray that
    // enters through a face it shares with another part does not enter there, unless
    // the whole volume's ray enters within that step.
    bool starts_at_entry(const Segment& s, float t, int k) const {
        if (k > 0) return false;
        if (s.entry_face) return true;
        if (!f_.part) return false;
        float enter, exit;
        this->whole_segment(s.origin, s.direction, enter, exit);
        return t - f_.step < enter;
    }
    // starts_at_entry() for the lanes `first` of a packet, at their first sample s.
    simd::Mask starts_at_entry(const Packet& p, const PacketSample& s,
                               simd::Mask first) const {
        using namespace simd;
        const Mask on_face = first & p.entry_face;
        if (!f_.part || none(first & ~on_face)) return on_face;
        const volvis::Vec3<Float> origin{p.ox, p.oy, p.oz}, direction{p.dx, p.dy, p.dz};
        Float enter, exit;
        this->whole_segment(origin, direction, enter, exit);
        return on_face | (first & (s.t - f_.step < enter));
    }
    // The table position of the sample a step before t, the front of the segment that
    // ends at t where that sample was not taken; a part takes it from its ghost voxels,
    // as the whole volume would. The sample is counted in `taken`.
    float front_position(const Segment& s, float t, std::uint64_t& taken) const {
        ++taken;
        return f_.lut.segments().position(filter_(s.at(t - f_.step)));
    }

    // Whether boundary or silhouette enhancement modulates opacity (shade_sample()).
    bool enhances() const {
        const ShadingSettings& shading = f_.scene.shading;
        return kUsesGradient && (shading.boundary.enabled || shading.silhouette.enabled);
    }
    // The opacity per reference step that gives opacity `alpha` over the step.
    float reference_opacity(float alpha) const {
        return alpha >= 1.f ? 1.f : 1.f - std::pow(1.f - alpha, 1.f / f_.step_ratio);
    }

    // trace_packets(): each turn takes one step (a brick test and a hop, or a pair of
    // samples) of each packet still open.
    template <int Count, bool kPreintegrated>
    [[gnu::noinline]] void composite_packets(const Packet* packets, int x0, const int* y0,
                                             Pixel* const* out,
                                             RenderStats& stats) const {
        using namespace simd;
        const Float threshold = splat(f_.scene.sampling.early_termination);
        // Where shading leaves opacity as it is, a sample that only some lanes take
        // waits in the queue (ShadingQueue); one that all lanes take is shaded at
        // once, after the queue, which may hold earlier samples of its lanes. The queue
        // pays for the vectors it fills, not for full ones: queuing every sample made
        // the 256^3 volume's Phong frames slower in three runs of four.
        const bool queues = kUsesGradient && shades_packets();
        const bool cells_tell = !f_.bricks->cells.empty();
        struct Ray {
            Float r, g, b, a, depth;
            Int taken;
            ShadingQueue queue;
            bool in_matter;  // the last pair composited something
            int k;
            bool busy;
            // Pre-integrated: the table positions of the samples at step back_k - 1,
            // the fronts of the segments that end at back_k (another back_k: none).
            Float back;
            int back_k;
        };
        Ray rays[Count];
        for (int i = 0; i < Count; ++i) {
            Ray& ray = rays[i];
            ray.r = ray.g = ray.b = ray.a = splat(0.f), ray.depth = splat(kInfinity);
            ray.taken = splat(0), ray.in_matter = false, ray.k = 0, ray.busy = true;
            ray.back = splat(0.f), ray.back_k = -1;
            if (f_.in_front) start_from_front(x0, y0[i], ray.r, ray.g, ray.b, ray.a);
        }
        // The transfer function's entry for each lane of sample s, step k (as good as any
        // in the lanes outside `lanes`), and where it is shaded (`shaded_at`).
        // Pre-integrated, the entry is the segment's that ends at s, shaded at its
        // middle as in trace(). Its front is the sample before where the ray took it
        // (ray.back), the sample itself where the segment starts at the ray's entry,
        // else a sample a step before s, taken now.
        auto entries_at = [&](const Packet& p, Ray& ray, const PacketSample& s, int k,
                              Mask lanes, Float entry[4],
                              PacketSample& shaded_at) VOLVIS_FORCE_INLINE {
            shaded_at = s;
            const Float value = sample(s.x, s.y, s.z, lanes);
            if constexpr (!kPreintegrated) {
                f_.lut.corrected_entries(f_.lut.index(value), entry);
            } else {
                const PreintegrationTable& segments = f_.lut.segments();
                const Float back = segments.position(value);
                const Mask continues =
                    ray.back_k == k ? lanes & p.takes(k - 1) : splat(0);
                Float front = ray.back;
                Mask from_entry = splat(0);
                if (const Mask fresh = lanes & ~continues; any(fresh)) {
                    from_entry = starts_at_entry(p, s, fresh & (p.k0 == k));
                    if (const Mask before = fresh & ~from_entry; any(before)) {
                        Float x, y, z;
                        p.position(s.t - f_.step, x, y, z);
                        front = select(before, segments.position(sample(x, y, z, before)),
                                       front);
                        ray.taken -= before;
                    }
                    front = select(from_entry, back, front);
                }
                ray.back = back, ray.back_k = k + 1;
                segments.at(front, back, entry);
                if constexpr (kUsesGradient) {
                    Float x, y, z;
                    p.position(s.t - 0.5f * f_.step, x, y, z);
                    shaded_at.x = select(from_entry, s.x, x);
                    shaded_at.y = select(from_entry, s.y, y);
                    shaded_at.z = select(from_entry, s.z, z);
                }
            }
        };
        // Composites sample s, shaded at `shaded_at`, with table entries `entry` in the
        // lanes `open`; returns the lanes it composited.
        auto accumulate = [&](const Packet& p, Ray& ray, const PacketSample& s,
                              const PacketSample& shaded_at, const Float entry[4],
                              Mask open) VOLVIS_FORCE_INLINE {
            Float cr = entry[0], cg = entry[1], cb = entry[2], alpha = entry[3];
            Mask take = open & (alpha > 0.f);
            if (none(take)) return take;
            const bool waits = queues && !all(take);
            if (kUsesGradient && !waits) {
                if (ray.queue.count > 0)
                    shade_queued(ray.queue, ray.queue.count, p, ray.r, ray.g, ray.b);
                shade_packet(shaded_at, take, cr, cg, cb, alpha, p);
            }
            Float w = select(take, (1.f - ray.a) * alpha, splat(0.f));
            ray.depth = select(take & (ray.a == 0.f), s.t, ray.depth);
            ray.a += w;
            // Shadows and ambient occlusion scale the colour the sample adds.
            if (f_.lighting) w *= f_.lighting->factor(s.x, s.y, s.z);
            if (waits) {
                ray.queue.push(take, {shaded_at.x, shaded_at.y, shaded_at.z},
                               {cr, cg, cb}, w);
                if (ray.queue.count >= kLanes)
                    shade_queued(ray.queue, kLanes, p, ray.r, ray.g, ray.b);
            } else {
                ray.r += w * cr, ray.g += w * cg, ray.b += w * cb;
            }
            return take;
        };
        auto step = [&](const Packet& p, Ray& ray) VOLVIS_FORCE_INLINE {
            const int k = ray.k;
            if (k >= p.n_max) return false;
            const Mask open = p.takes(k) & (ray.a < threshold), later = p.starts_after(k);
            if (none(open)) {
                ray.k = p.first_start(later);
                return true;
            }
            // The lanes of the next sample, before this one composites.
            const Mask next_lanes = p.takes(k + 1) & (ray.a < threshold);
            PacketSample s = sample_at(p, k);
            PacketSample shaded_at;
            Float entry[4];
            // Pre-integrated, the segments that end at step k where the bricks or
            // cells are clear start at the sample before: where the ray took it, in
            // matter, sample k is taken alone before the packet skips (the segments
            // between clear samples are clear, and the first one after the skip
            // starts a step before it, taken then).
            auto skips = [&]() VOLVIS_FORCE_INLINE {
                if (!kPreintegrated || ray.back_k != k || none(open & p.takes(k - 1)))
                    return true;
                ray.taken -= open;
                entries_at(p, ray, s, k, open, entry, shaded_at);
                accumulate(p, ray, s, shaded_at, entry, open);
                ray.back_k = -1;
                ray.k = k + 1;
                return false;
            };
            if (!ray.in_matter) {
                PacketBrick brick = brick_at(s);
                Float distance =
                    gather_lanes(f_.bricks->clear_distance.data(), brick.index);
                const Mask tested = open | later;
                const Mask visible = tested & (distance == 0.f);
                if (none(open & visible)) {
                    if (!skips()) return true;
                    // Up to the first lane that starts later in a visible brick.
                    ray.k = std::min(next_brick_sample(p, k, tested & ~visible, s, brick,
                                                       distance - 1.f),
                                     p.first_start(visible));
                    return true;
                }
                // A pair none of whose open lanes lies in a cell that can reconstruct to
                // a visible value composites nothing.
                if (cells_tell && none(in_visible_cell(s, open)) &&
                    (k + 1 == p.n_max ||
                     none(in_visible_cell(sample_at(p, k + 1), next_lanes)))) {
                    if (!skips()) return true;
                    ray.k = k + 2;
                    return true;
                }
            }
            ray.taken -= open;  // a set lane is -1
            if (this->prefetches())
                this->template prefetch<kUsesGradient>(p, k + kPrefetchAhead);
            entries_at(p, ray, s, k, open, entry, shaded_at);
            if (k + 1 == p.n_max) {
                accumulate(p, ray, s, shaded_at, entry, open);
                return false;
            }
            PacketSample next = sample_at(p, k + 1), next_shaded_at;
            Float next_entry[4];
            entries_at(p, ray, next, k + 1, next_lanes, next_entry, next_shaded_at);
            Mask composited = accumulate(p, ray, s, shaded_at, entry, open);
            Mask next_open = p.takes(k + 1) & (ray.a < threshold);
            ray.taken -= next_open;
            composited |= accumulate(p, ray, next, next_shaded_at, next_entry, next_open);
            ray.in_matter = any(composited);
            ray.k = k + 2;
            return true;
        };
        take_turns<Count>(packets, rays, step);
        for (int i = 0; i < Count; ++i) {
            Ray& ray = rays[i];
            if (ray.queue.count > 0)
                shade_queued(ray.queue, ray.queue.count, packets[i], ray.r, ray.g, ray.b);
            for (int lane = 0; lane < kLanes; ++lane) {
                stats.samples += std::uint64_t(ray.taken[lane]);
                out[i][lane] = {{ray.r[lane], ray.g[lane], ray.b[lane], ray.a[lane]},
                                ray.depth[lane]};
            }
        }
    }

    // The lanes' pixels of the parts in front (RenderOptions::in_front), for the packet
    // of the block whose top left pixel is (x0, y0); lanes beyond the image start empty.
    void start_from_front(int x0, int y0, simd::Float& r, simd::Float& g, simd::Float& b,
                          simd::Float& a) const {
        const Image& front = *f_.in_front;
        for (int lane = 0; lane < simd::kLanes; ++lane) {
            const int x = x0 + lane % kBlockX, y = y0 + lane / kBlockX;
            if (x >= front.width() || y >= front.height()) continue;
            const Rgba& pixel = front.at(x, y);
            r[lane] = pixel.r, g[lane] = pixel.g, b[lane] = pixel.b, a[lane] = pixel.a;
        }
    }

    // Shades the first n (at most kLanes) samples of `queue`, adds them to the colours
    // (r, g, b) of their lanes and drops them from it.
    void shade_queued(ShadingQueue& queue, int n, const Packet& p, simd::Float& r,
                      simd::Float& g, simd::Float& b) const {
        using namespace simd;
        using Q = ShadingQueue;
        const Mask entries = lane_index() < n;
        // Beyond the n entries lie those of earlier samples, or nothing yet.
        auto first = [&](Q::Column c) {
            return select(entries, queue.first(c), splat(0.f));
        };
        const Int lane = select(entries, queue.first_lanes(), splat(0));
        simd::Vec3 color{first(Q::kRed), first(Q::kGreen), first(Q::kBlue)};
        shade(f_.scene.shading, color,
              f_.gradients->template interpolate<Offsets>(
                  filter_.data(), first(Q::kX), first(Q::kY), first(Q::kZ), entries),
              f_.max_gradient,
              {permute(p.to_eye.x, lane), permute(p.to_eye.y, lane),
               permute(p.to_eye.z, lane)},
              this->to_light_);
        const Float w = first(Q::kWeight);
        const Float add[3] = {w * color.x, w * color.y, w * color.z};
        Float* sum[3] = {&r, &g, &b};
        // Entries `from` and on, in the lanes `set` (rising, one entry each), added to
        // their lanes as the packet would have added them.
        auto add_run = [&](int from, unsigned set) {
            const Mask lanes = mask_of(set);
            for (int c = 0; c < 3; ++c)
                *sum[c] = select(lanes, *sum[c] + expand(lanes, shift_down(add[c], from)),
                                 *sum[c]);
        };
        // The entries of one sample lie in rising lanes, so an entry whose lane does not
        // rise from the one before starts a later sample: run by run, in the order they
        // were taken.
        int from = 0;
        unsigned set = 0;
        for (int i = 0; i < n; ++i) {
            if (i > from && lane[i] <= lane[i - 1]) add_run(from, set), from = i, set = 0;
            set |= 1u << lane[i];
        }
        add_run(from, set);
        queue.drop(n);
    }

    // Shades the colours (cr, cg, cb) of sample s in the lanes `take`, and where an
    // enhancement is on, modulates their opacity.
    void shade_packet(const PacketSample& s, simd::Mask take, simd::Float& cr,
                      simd::Float& cg, simd::Float& cb, simd::Float& alpha,
                      const Packet& p) const {
        if (shades_packets()) {
            simd::Vec3 color{cr, cg, cb};
            shade(f_.scene.shading, color,
                  f_.gradients->template interpolate<Offsets>(filter_.data(), s.x, s.y,
                                                              s.z, take),
                  f_.max_gradient, p.to_eye, this->to_light_);
            cr = color.x, cg = color.y, cb = color.z;
            return;
        }
        // The opacity per reference step: the table's, or a segment's (s lies at the
        // segment's middle, not at a sample).
        const bool segments = f_.lut.preintegrated();
        simd::Int i{};
        if (!segments) i = f_.lut.index(sample(s.x, s.y, s.z, take));
        for (int lane = 0; lane < simd::kLanes; ++lane) {
            if (!take[lane]) continue;
            Rgb color;
            float lane_alpha = alpha[lane];
            const Rgba entry = segments ? Rgba{cr[lane], cg[lane], cb[lane],
                                               reference_opacity(lane_alpha)}
                                        : f_.lut.entry(i[lane]);
            shade_sample({s.x[lane], s.y[lane], s.z[lane]}, entry, p.segment(lane).to_eye,
                         color, lane_alpha);
            cr[lane] = color.r, cg[lane] = color.g, cb[lane] = color.b;
            alpha[lane] = lane_alpha;
        }
    }

    // The `open` lanes of sample s whose cell can reconstruct to a visible value.
    VOLVIS_FORCE_INLINE simd::Mask in_visible_cell(const PacketSample& s,
                                                   simd::Mask open) const {
        return open & (this->template cell_code<1>(s, f_.bricks->cells.data()) != 0);
    }

    // The colour and opacity of a composited sample at p whose colour and opacity per
    // reference step are `entry` (a table entry, or a segment's): the colour shaded
    // with the gradient at p, and where an enhancement is on, the opacity modulated and
    // corrected for the step (`alpha` holds the corrected opacity on entry). A non-zero
    // `flat` (flat_normal()) is shaded in place of the gradient's direction.
    void shade_sample(Vec3f p, const Rgba& entry, Vec3f to_eye, Rgb& color, float& alpha,
                      Vec3f flat = {}) const {
        const ShadingSettings& shading = f_.scene.shading;
        Vec3f g = gradient(p);
        if (enhances())
            alpha = correct_opacity(
                std::min(
                    entry.a * enhancement_factor(shading, g, f_.max_gradient, to_eye),
                    1.f),
                f_.step_ratio);
        // A flat cut face's normal is a unit vector, significant whatever the volume.
        const bool flat_face = flat != Vec3f{};
        color = shade(shading, entry.rgb(), flat_face ? flat : g,
                      flat_face ? 0.f : f_.max_gradient, to_eye, this->to_light_);
    }
};

template <typename Filter>
using UnshadedComposite = CompositeIntegrator<Filter, false>;
template <typename Filter>
using ShadedComposite = CompositeIntegrator<Filter, true>;

}  // namespace

void render_composite(const Frame& frame, const Volume& volume, Image& image,
                      const RenderOptions& options, RenderStats& stats) {
    if (needs_gradient(frame.scene.shading))
        render_with_filter<ShadedComposite>(frame, volume, image, options, stats);
    else
        render_with_filter<UnshadedComposite>(frame, volume, image, options, stats);
}

}  // namespace volvis
