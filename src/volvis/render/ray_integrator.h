// RayIntegrator: what the five integrators (integrators/*.cpp) share for one
// reconstruction filter: a pixel's ray clipped to the volume, packets of rays and their
// steps over bricks, prefetching, and the lookups of samples. Each integrator derives
// from it and adds its mode's scalar form (trace()) and, where the mode has one, its
// packet form (trace_packets()); tile_renderer.h drives them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>

#include "volvis/render/brick_intervals.h"
#include "volvis/render/frame.h"
#include "volvis/render/image.h"
#include "volvis/render/packet.h"
#include "volvis/render/shading.h"
#include "volvis/util/cpu_caches.h"
#include "volvis/util/force_inline.h"
#include "volvis/util/simd.h"

namespace volvis {

// What an integrator without packets, or whose rows need nothing of the packet to their
// left, carries from one packet to the next in a row of a tile.
struct NoRowState {};

// A half-space p . normal <= distance that a cut keeps, in index space.
struct IndexHalfSpace {
    Vec3f normal;
    float distance;
    Vec3f world_normal;  // unit length, for flat cut faces
};

template <typename Filter>
class RayIntegrator {
  public:
    RayIntegrator(const Frame& frame, Filter filter)
        : f_(frame),
          filter_(filter),
          to_light_(frame.camera.to_world(light_direction(frame.scene.shading.light))),
          voxels_beyond_cache_(std::int64_t(frame.voxels.dims.x) * frame.voxels.dims.y *
                                   frame.voxels.dims.z *
                                   std::int64_t(sizeof(*filter.data())) >
                               kLastLevelCacheBytes) {
        // World points are index points times the spacing: n . (p spacing) = (n spacing)
        // . p. The crop box is its six faces' half-spaces.
        const Vec3f spacing = Vec3f(1.f, 1.f, 1.f) / f_.inv_spacing;
        auto keep = [&](Vec3f normal, float distance) {
            cuts_[std::size_t(cut_count_++)] = {normal * spacing, distance,
                                                normal * (1.f / length(normal))};
        };
        const ClipSettings& clip = f_.scene.clip;
        for (const ClipPlane& plane : clip.planes) keep(plane.normal, plane.distance);
        if (clip.crop)
            for (int a = 0; a < 3; ++a) {
                Vec3f axis{0.f, 0.f, 0.f};
                axis[a] = 1.f;
                keep(axis, clip.crop->max[a]);
                keep(-axis, -clip.crop->min[a]);
            }
    }

    // The ray through pixel (px, py) clipped to the box, or none if it misses; counts
    // the rays that hit.
    std::optional<Segment> segment(int px, int py, RenderStats& stats) const {
        Ray ray = f_.camera.ray(float(px), float(py));
        Vec3f origin = ray.origin * f_.inv_spacing,
              direction = ray.direction * f_.inv_spacing;
        float t_enter, t_exit;
        if (!intersect_box(origin, direction, f_.box.lo, f_.box.hi, t_enter, t_exit))
            return std::nullopt;
        int cut = -1;
        if (cut_count_ > 0 && !clip(origin, direction, t_enter, t_exit, &cut))
            return std::nullopt;
        ++stats.rays;
        bool entry_face = true, exit_face = true;
        if (f_.part)
            take_part_samples(origin, direction, t_enter, t_exit,
                              f_.scene.sampling.jitter ? pixel_hash(px, py) : 0.f,
                              entry_face, exit_face);
        Segment s{origin, direction, -ray.direction, t_enter, t_exit, f_.part_offset};
        s.entry_face = entry_face, s.exit_face = exit_face;
        if (cut >= 0) s.cut_normal = cuts_[std::size_t(cut)].world_normal;
        return s;
    }

    Packet packet(int x0, int y0, int x1, int y1, RenderStats& stats) const {
        using namespace simd;
        const Int px = x0 + (lane_index() & (kBlockX - 1)),
                  py = y0 + lane_index() / kBlockX;
        volvis::Vec3<Float> origin, direction;
        f_.camera.ray(to_float(px), to_float(py), origin, direction);
        Float to_eye_x = -direction.x, to_eye_y = -direction.y, to_eye_z = -direction.z;
        const Vec3f& inv = f_.inv_spacing;
        origin = {origin.x * inv.x, origin.y * inv.y, origin.z * inv.z};
        direction = {direction.x * inv.x, direction.y * inv.y, direction.z * inv.z};
        Float t_enter, t_exit;
        Mask hit =
            intersect_box(origin, direction, f_.box.lo, f_.box.hi, t_enter, t_exit) &
            (px < x1) & (py < y1);
        if (cut_count_ > 0) hit &= clip(origin, direction, t_enter, t_exit);
        // One named packet, returned on every path: the caller's copy is made in place.
        Packet p;
        // No lane samples: every field zero, as the lanes that miss hold them below (but
        // t0, which with jitter is the jitter there; nothing reads it without samples).
        if (none(hit)) p = Packet{};
        p.offset = f_.part_offset;
        p.offset_set = f_.part_offset != Vec3f(0.f, 0.f, 0.f);
        if (none(hit)) return p;
        Float jitter = splat(0.f);
        if (f_.scene.sampling.jitter)
            for (int lane = 0; lane < kLanes; ++lane)
                jitter[lane] = pixel_hash(px[lane], py[lane]);
        Mask entry_face = hit, exit_face = hit;
        if (f_.part)
            take_part_samples(origin, direction, t_enter, t_exit, jitter, entry_face,
                              exit_face);
        // Lanes that miss hold a ray at the origin, which samples nothing.
        auto kept = [hit](Float v) { return select(hit, v, splat(0.f)); };
        p.ox = kept(origin.x), p.oy = kept(origin.y), p.oz = kept(origin.z);
        p.dx = kept(direction.x), p.dy = kept(direction.y), p.dz = kept(direction.z);
        p.to_eye = {kept(to_eye_x), kept(to_eye_y), kept(to_eye_z)};
        p.t_enter = kept(t_enter), p.t_exit = kept(t_exit);
        p.hit = hit;
        p.entry_face = entry_face, p.exit_face = exit_face;
        p.t0 = first_sample(p.t_enter, jitter);
        p.n = select(hit, sample_count(p.t0, p.t_exit), splat(0));
        // A lane's first step: the steps from the packet's first sample to its own
        // (rounded, for the jitter).
        float first = kInfinity;
        for (int lane = 0; lane < kLanes; ++lane)
            if (p.n[lane] > 0) first = std::min(first, p.t0[lane]);
        p.k0 = splat(0);
        if (first < kInfinity)
            p.k0 = select(p.n > 0, to_int((p.t0 - first) * (1.f / f_.step) + 0.5f), p.k0);
        p.k_end = p.k0 + p.n, p.k0_steps = to_float(p.k0);
        for (int lane = 0; lane < kLanes; ++lane) {
            p.n_max = std::max(p.n_max, p.k_end[lane]);
            p.last_start = std::max(p.last_start, p.k0[lane]);
            stats.rays += hit[lane] != 0;
        }
        auto per_voxel = [&](Float d) {
            Float step = d * f_.step;
            return select(step == 0.f, splat(0.f), 1.f / step);
        };
        p.samples_x = per_voxel(p.dx), p.samples_y = per_voxel(p.dy);
        p.samples_z = per_voxel(p.dz);
        return p;
    }

    // Whether the frame traces packets, where the mode has them.
    bool packets() const { return f_.packets; }
    // Whether cut faces are shaded flat (Segment::cut_normal), which only trace() does.
    bool flat_cut_faces() const { return cut_count_ > 0 && f_.scene.clip.flat_faces; }

    // What the ray of pixel (px, py) starts from: the pixel of the parts in front
    // (RenderOptions::in_front), or nothing.
    Pixel start_pixel(int px, int py) const {
        if (!f_.in_front) return {};
        return {f_.in_front->at(px, py), kInfinity};
    }

  protected:
    using Offsets = typename Filter::LaneOffsets;

    // The filter's packet sample at (x, y, z), needed in the lanes `lanes` only: a filter
    // that can tell (CubicFilter) spares the others its slow path.
    VOLVIS_FORCE_INLINE simd::Float sample(simd::Float x, simd::Float y, simd::Float z,
                                           simd::Mask lanes) const {
        if constexpr (requires { filter_(x, y, z, lanes); })
            return filter_(x, y, z, lanes);
        else
            return filter_(x, y, z);
    }

    // Whether packets shade all their lanes at once: with the gradient field's gradients
    // and no enhancement, which modulates opacity (else shade_sample() per lane).
    bool shades_packets() const {
        const ShadingSettings& shading = f_.scene.shading;
        bool cubic_gradient = false;
        if constexpr (requires { filter_.gradient(Vec3f{}); })
            cubic_gradient = f_.scene.sampling.cubic_gradient;
        return !cubic_gradient && !shading.boundary.enabled &&
               !shading.silhouette.enabled;
    }

    // Step k of every lane of a packet (see PacketSample).
    VOLVIS_FORCE_INLINE PacketSample sample_at(const Packet& p, int k) const {
        PacketSample s;
        // The whole numbers k - k0 are exact as floats.
        simd::Float j = float(k) - p.k0_steps;
        if (k < p.last_start) j = simd::max(j, simd::splat(0.f));
        s.t = p.t0 + j * f_.step;
        p.position(s.t, s.x, s.y, s.z);
        return s;
    }
    // The brick of each lane of a sample.
    VOLVIS_FORCE_INLINE PacketBrick brick_at(const PacketSample& s) const {
        PacketBrick b;
        b.cell = cell_position(f_.bricks->brick_grid, s.x, s.y, s.z);
        b.index = cell_index(f_.bricks->brick_grid, b.cell);
        return b;
    }

    // The step after k at which the first of the `open` lanes, whose sample at k (or first
    // sample, for a lane that starts later) lies in `brick`, leaves the cube of bricks
    // within `radius` of it (a whole number per lane).
    int next_brick_sample(const Packet& p, int k, simd::Mask open, const PacketSample& s,
                          const PacketBrick& brick, simd::Float radius) const {
        using namespace simd;
        const CellPosition& b = brick.cell;
        const float size = f_.bricks->brick_grid.size;
        // Infinite along an axis the lane does not advance on.
        auto before_face = [&](Float at, Float d, Int brick, Float samples_per_voxel) {
            Float face =
                (to_float(brick) + select(d > 0.f, radius + 1.f, -radius)) * size;
            return select(d == 0.f, splat(kInfinity), (face - at) * samples_per_voxel);
        };
        // A count of zero or less (the sample on the face it leaves by, or put beyond it
        // by rounding) leaves the cube at the next sample.
        Float before = min(min(before_face(s.x, p.dx, b.x, p.samples_x),
                               before_face(s.y, p.dy, b.y, p.samples_y)),
                           before_face(s.z, p.dz, b.z, p.samples_z));
        // A lane that starts later counts from its start on, not beyond it if rounding
        // put its first sample beyond the face.
        if (k < p.last_start) {
            const Mask later = p.starts_after(k);
            before =
                select(later, max(before, splat(0.f)) + (p.k0_steps - float(k)), before);
        }
        before = select(open, max(before, splat(0.f)), splat(kInfinity));
        float skip = min_lane(before);
        if (skip >= float(p.n_max - k)) return p.n_max;
        return k + std::max(1, int(std::ceil(skip)));
    }

    // Asks the caches for the voxels of sample k of a packet, some samples before it is
    // taken: in the lanes kPrefetchLanes, spread over the packet's rows and columns, the
    // rows along x of the cell's four corners (or its two rows of the filter's
    // VoxelPairs), and with kGradientRows also the other eight rows that the voxel
    // gradient reads (GradientField::interpolate(voxels, ...) reads the rows y - 1 ..
    // y + 2 by z - 1 .. z + 2 but the four outer corners). A packet's lanes cross new
    // rows of voxels every sample or two, each a new cache line that no other packet has
    // read for a while, and the filter waits for them. The rows of the other lanes lie
    // mostly between those of these, or are those of the samples before and after.
    template <bool kGradientRows = false>
    VOLVIS_FORCE_INLINE void prefetch(const Packet& p, int k) const {
        using namespace simd;
        const PacketSample s = sample_at(p, k);
        const Grid& g = f_.voxels;
        const Offsets offset = g.offsets<Offsets>(g.linear_cell(g.clamped(s.x, 0), 0),
                                                  g.linear_cell(g.clamped(s.y, 1), 1),
                                                  g.linear_cell(g.clamped(s.z, 2), 2));
        const std::ptrdiff_t dy = g.upper_corner(1), dz = g.upper_corner(2);
        // The outer rows of a cell at the border of the volume lie outside it: the
        // addresses are hints, never read, so they are formed as integers.
        const auto voxels = reinterpret_cast<std::uintptr_t>(filter_.data());
        constexpr std::ptrdiff_t kSize = sizeof(*filter_.data());
        // From the filter's VoxelPairs, the rows at y and y + 1 hold the cell's corners.
        const void* pairs = nullptr;
        if constexpr (requires { filter_.pairs(); }) pairs = filter_.pairs();
        const std::ptrdiff_t corner_rows[] = {0, dy, dz, dz + dy};
        const std::ptrdiff_t gradient_rows[] = {-dz, -dz + dy, 2 * dz, 2 * dz + dy,
                                                -dy, dz - dy,  2 * dy, dz + 2 * dy};
        // The prefetches stand in this function's own body: from a lambda that only
        // prefetched, GCC 12 deleted every call as one without effects.
        for (int lane : kPrefetchLanes) {
            const std::uintptr_t cell = voxels + std::uintptr_t(offset[lane] * kSize);
            if (pairs) {
                const std::uintptr_t pair = reinterpret_cast<std::uintptr_t>(pairs) +
                                            std::uintptr_t(offset[lane] * 2 * kSize);
                __builtin_prefetch(reinterpret_cast<const void*>(pair));
                __builtin_prefetch(
                    reinterpret_cast<const void*>(pair + std::uintptr_t(dy * 2 * kSize)));
            }
            // The gradients read the corner rows of the voxels too.
            if (!pairs || kGradientRows)
                for (std::ptrdiff_t along : corner_rows)
                    __builtin_prefetch(reinterpret_cast<const void*>(
                        cell + std::uintptr_t(along * kSize)));
            if constexpr (kGradientRows)
                for (std::ptrdiff_t along : gradient_rows)
                    __builtin_prefetch(reinterpret_cast<const void*>(
                        cell + std::uintptr_t(along * kSize)));
        }
    }
    // Whether the voxels outgrow the last-level cache, so that the packets' loads wait on
    // memory: there prefetch() hides the wait; below it the voxels stay in the cache from
    // one frame to the next and prefetching only adds instructions, except in MIP, whose
    // runs of samples read every row they ask for (the 256^3 and 512^3 cases of
    // bench/compare_builds.py with and without prefetching).
    bool prefetches() const { return voxels_beyond_cache_; }

    // The lanes whose rows prefetch() asks for, spread over the packet's rows and
    // columns: the diagonal of 4 x 4 lanes, the corners of 4 x 2, all of 4 x 1.
    static constexpr std::array<int, 4> kPrefetchLanes =
        simd::kLanes == 16  ? std::array{0, 5, 10, 15}
        : simd::kLanes == 8 ? std::array{0, 3, 4, 7}
                            : std::array{0, 1, 2, 3};
    // Samples ahead: far enough for the loads to arrive, near enough to stay in the
    // caches (eight lanes take their samples in half the time, so look further).
    static constexpr int kPrefetchAhead = simd::kLanes == 16 ? 8 : 12;

    // The code of each lane's cell of sample s in `codes`, Bits bits per cell
    // (BrickClassification::cells, for bricks of 4^3 cells).
    template <int Bits>
    VOLVIS_FORCE_INLINE simd::Int cell_code(const PacketSample& s,
                                            const std::uint32_t* codes) const {
        using namespace simd;
        static_assert(MinMaxGrid::kFineBrick == 4);
        const Grid& g = f_.voxels;
        const Int cx = g.linear_cell(g.clamped(s.x, 0), 0),
                  cy = g.linear_cell(g.clamped(s.y, 1), 1),
                  cz = g.linear_cell(g.clamped(s.z, 2), 2);
        const Vec3i& bricks = f_.bricks->brick_grid.dims;
        const Int brick = (cx >> 2) + bricks.x * ((cy >> 2) + bricks.y * (cz >> 2));
        const Int bit = Bits * ((cx & 3) + ((cy & 3) << 2) + ((cz & 3) << 4));
        alignas(sizeof(Int)) std::int32_t at[kLanes];
        // 32 bits hold it: a word holds the codes of 16 or 32 cells.
        const Int word_index = (2 * Bits) * brick + (bit >> 5);
        std::memcpy(at, &word_index, sizeof at);
        Int word;
        load_lane_words<std::uint32_t>(codes, at, &word);
        return (word >> (bit & 31)) & ((1 << Bits) - 1);
    }

    // The first sample lies on the global grid t = k * step (so neighbouring rays sample
    // common planes), shifted by the pixel's jitter in [0, 1) if enabled. F is float, or
    // simd::Float for a packet's rays.
    float first_sample(const Segment& s, int px, int py) const {
        return first_sample(s.t_enter,
                            f_.scene.sampling.jitter ? pixel_hash(px, py) : 0.f);
    }
    template <typename F>
    F first_sample(F t_enter, F jitter) const {
        return (simd::ceil(t_enter / f_.step - jitter) + jitter) * f_.step;
    }

    // For a part (Frame::part): narrows the segment [t_enter, t_exit] of a ray through the
    // brick, in the whole volume's index space, to the samples that are the part's. Where
    // the ray leaves through a face shared with another brick (not through the whole
    // volume's), the brick behind takes the samples from its first one on, which it finds
    // by first_sample() from the same t (the face's, computed alike by both bricks): this
    // brick ends half a step before that sample. Isosurfaces start one or two samples
    // before a shared face they enter through, never before the whole volume, so that
    // the crossing between the last sample in front of the face and the first behind it
    // is found here; those samples are also the brick's in front, which finds any
    // crossing before them. The slicer takes one sample on its plane, where the brick
    // holds it, and is left as it is. F is float, or simd::Float for a packet's rays;
    // entry_face and exit_face (bool, or simd::Mask) lose the rays whose ends lie on
    // shared faces.
    template <typename F, typename M>
    void take_part_samples(const Vec3<F>& origin, const Vec3<F>& direction, F& t_enter,
                           F& t_exit, F jitter, M& entry_face, M& exit_face) const {
        if (f_.scene.mode == RenderMode::Slicer) return;
        F whole_enter, whole_exit;
        whole_segment(origin, direction, whole_enter, whole_exit);
        entry_face = entry_face & M(t_enter <= whole_enter);
        exit_face = exit_face & M(t_exit >= whole_exit);
        const F behind = simd::ceil(t_exit / f_.step - jitter);
        t_exit =
            simd::select(t_exit < whole_exit, (behind - 0.5f + jitter) * f_.step, t_exit);
        if (f_.scene.mode == RenderMode::Isosurface)
            t_enter =
                simd::select(t_enter > whole_enter,
                             simd::max(t_enter - 1.5f * f_.step, whole_enter), t_enter);
    }
    // For a part (Frame::part): where the ray enters and leaves the whole volume, as
    // the cuts leave it. F is float, or simd::Float for a packet's rays.
    template <typename F>
    void whole_segment(const Vec3<F>& origin, const Vec3<F>& direction, F& enter,
                       F& exit) const {
        intersect_box(origin, direction, f_.whole.lo, f_.whole.hi, enter, exit);
        if (cut_count_ > 0) clip(origin, direction, enter, exit);
    }
    // Narrows [t_enter, t_exit] of a ray in index space to what the cuts keep, and says
    // whether anything is left: for F = float, or for kLanes rays at once (F =
    // simd::Float, a mask of the lanes). With `cut`, a scalar ray's is the index of the
    // half-space it enters through where one moved t_enter, else it stays -1.
    template <typename F>
    auto clip(const Vec3<F>& origin, const Vec3<F>& direction, F& t_enter, F& t_exit,
              int* cut = nullptr) const {
        using Mask = decltype(t_enter <= t_exit);  // bool, or simd::Mask
        Mask meets = t_enter <= t_exit;
        for (int i = 0; i < cut_count_; ++i) {
            const IndexHalfSpace& h = cuts_[std::size_t(i)];
            const F along = h.normal.x * direction.x + h.normal.y * direction.y +
                            h.normal.z * direction.z;
            const F above = h.normal.x * origin.x + h.normal.y * origin.y +
                            h.normal.z * origin.z - h.distance;
            // A ray parallel to the plane lies wholly on one side of it.
            const Mask crosses = along != 0.f;
            meets = meets & (crosses | Mask(above <= 0.f));
            const F t = -above / simd::select(crosses, along, F{} + 1.f);
            const Mask enters = Mask(along < 0.f) & Mask(t > t_enter);
            if constexpr (std::is_same_v<F, float>)
                if (cut && enters) *cut = i;
            t_enter = simd::select(enters, t, t_enter);
            t_exit = simd::select(along > 0.f, simd::min(t_exit, t), t_exit);
        }
        return Mask(meets & Mask(t_enter <= t_exit));
    }

    // The normal that sample k of a ray is shaded with in place of its gradient: the
    // cut face's for the first sample behind it where cut faces are flat, else zero.
    Vec3f flat_normal(const Segment& s, int k) const {
        return k == 0 && f_.scene.clip.flat_faces ? s.cut_normal : Vec3f{};
    }

    int sample_count(const Segment& s, float t0) const {
        return t0 > s.t_exit ? 0 : int((s.t_exit - t0) / f_.step) + 1;
    }
    simd::Int sample_count(simd::Float t0, simd::Float t_exit) const {
        return simd::select(t0 > t_exit, simd::splat(0),
                            simd::to_int((t_exit - t0) / f_.step) + 1);
    }

    // The intervals of the n samples at t0 + k step that lie in each brick the segment
    // crosses, front to back.
    BrickIntervals intervals(const Segment& s, float t0, int n) const {
        return BrickIntervals(*f_.grid, s, t0, n, f_.step);
    }

    Vec3f gradient(Vec3f p) const {
        if constexpr (requires { filter_.gradient(p); }) {
            if (f_.scene.sampling.cubic_gradient)
                return filter_.gradient(p) * f_.inv_spacing;
        }
        return f_.gradients->interpolate(p);
    }

    // Grey over the volume's range (opaque), or the transfer function's colour.
    Rgba map_value(float v, bool use_transfer_function) const {
        return value_color(v, use_transfer_function, f_.lut, f_.range);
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
    Vec3f to_light_;  // world space, unit length (shading.h)
    // The clipping planes' and the crop box's half-spaces (ClipSettings).
    std::array<IndexHalfSpace, ClipSettings::kMaxPlanes + 6> cuts_{};
    int cut_count_ = 0;
    bool voxels_beyond_cache_;  // prefetches()
};

}  // namespace volvis
