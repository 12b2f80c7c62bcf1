#include "volvis/render/renderer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <vector>

#include "volvis/render/camera.h"
#include "volvis/render/lookup_tables.h"
#include "volvis/render/shading.h"
#include "volvis/sample/filters.h"
#include "volvis/util/simd.h"
#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

// 64x64 pixel tiles: neighbouring rays share the cache lines of their bricks (2-2.7x
// over whole rows on 512^3 volumes).
constexpr int kTileSize = 64;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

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

// Cubic cells `size` voxels wide, dims of them along the axes, cell (0, 0, 0) at the
// origin of index space.
struct CellGrid {
    Vec3i dims{1, 1, 1};
    float size = 1.f;
};

}  // namespace

// What a frame's mode knows of the bricks to step over empty space. It depends on the
// grid (which the filter and the mode choose), the mode and what the scene classifies by
// (the visible table entries, the iso value), not on the camera: VolumeData keeps the
// last one, which the next frame takes over if it would classify alike (a turning
// camera).
struct BrickClassification {
    // What it was made for.
    // The volume's grid for the frame's filter, kept while the classification is.
    std::shared_ptr<const MinMaxGrid> grid{};
    RenderMode mode = RenderMode::Composite;
    std::vector<int> visible_before;  // composite, 2D: visible table entries before each
    float iso = 0.f;

    LargeArray<std::uint8_t> visible;  // composite, 2D: the transfer function shows it
    LargeArray<float> brick_max;       // MIP: the brightest value each brick can hold
    // Isosurfaces: per brick -1 (wholly below the iso value), 1 (wholly above) or 0.
    LargeArray<std::int8_t> iso_side;
    // The bricks as a cell grid, and per brick how far (in bricks, Chebyshev distance,
    // capped) the nearest brick is that a packet may not step over: a visible one for
    // compositing, one not wholly below or not wholly above the iso value for lanes
    // below or above it. A lane at distance D crosses no such brick before it leaves
    // the cube of bricks within D - 1 of its own.
    CellGrid brick_grid;
    LargeArray<std::uint8_t> clear_distance, below_distance, above_distance;
    // Per cell of the bricks that a packet cannot step over, what it can reconstruct
    // to (cell_codes()); empty until the classification serves a second frame
    // (wants_cell_codes()). Compositing: one bit, whether a visible value. Isosurfaces:
    // two, kIsoSpanned where it can reach the iso value, else kIsoBelow where it lies
    // wholly below it (neither: wholly above).
    LargeArray<std::uint32_t> cells;
    static constexpr std::uint32_t kIsoSpanned = 1, kIsoBelow = 2;
    // MIP: for each of kMipLevels thresholds (level j at level_min + j level_width, the
    // volume's range in equal steps), per brick the distance as above to the nearest
    // brick whose maximum reaches it, level after level. A lane that can gain nothing
    // below a threshold leaves the cube of bricks that lie below it in one step.
    static constexpr int kMipLevels = 8;
    float level_min = 0.f, level_width = 0.f;
    LargeArray<std::uint8_t> reaching_distance;
    // The threshold of level `level` (a float, or one per lane): one expression where
    // the fields are made and where a lane picks its level, so the two round alike.
    template <typename F>
    F level_threshold(F level) const {
        return level_min + level * level_width;
    }

    bool made_for(const BrickClassification& key) const {
        return grid == key.grid && mode == key.mode && iso == key.iso &&
               visible_before == key.visible_before;
    }
};

namespace {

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
    // Empty-space skipping: the volume's bricks and what the mode knows of each.
    std::shared_ptr<const MinMaxGrid> grid{};
    std::shared_ptr<const BrickClassification> bricks{};
    bool packet_offsets_fit = false;  // whether packets may trace this volume
    Grid voxels{Vec3i(1, 1, 1)};      // the volume's cells, as the filters find them
};

// The composited samples of a packet that wait to be shaded. Where shading leaves
// opacity as it is, a sample's weight in its pixel, (1 - a) alpha, is known before
// its colour is shaded, so a packet can composite the opacities as it goes and
// queue the positions, colours and weights of the samples it takes; the queue
// shades them kLanes at a time, whichever lanes they come from. A packet's own
// samples leave more than a third of the gradient's lanes idle (CT head: 10.3 of 16
// lanes per shaded sample on average; 256^3: 12.1). With eight lanes the queue still
// pays on the CT head (1.04x; 1.00x on the 256^3 volume).
struct ShadingQueue {
    // kLanes to shade, and up to kLanes - 1 more from the sample that filled them.
    static constexpr int kCapacity = 2 * simd::kLanes;
    enum Column { kX, kY, kZ, kRed, kGreen, kBlue, kWeight, kLane, kColumns };
    alignas(64) float column[kColumns][kCapacity];
    int count = 0;

    // Appends the lanes `take` of the samples at `position`, with their colours and
    // weights.
    void push(simd::Mask take, const simd::Vec3& position, const simd::Vec3& color,
              simd::Float weight) {
        using namespace simd;
        const Int values[kColumns] = {
            std::bit_cast<Int>(position.x), std::bit_cast<Int>(position.y),
            std::bit_cast<Int>(position.z), std::bit_cast<Int>(color.x),
            std::bit_cast<Int>(color.y),    std::bit_cast<Int>(color.z),
            std::bit_cast<Int>(weight),     lane_index()};
        for (int c = 0; c < kColumns; ++c) {
            const Int packed = compress(take, values[c]);
            std::memcpy(&column[c][count], &packed, sizeof packed);
        }
        count += simd::count(take);
    }
    // The first kLanes entries of a column, and of the lanes' column.
    simd::Float first(Column c) const {
        simd::Float v;
        std::memcpy(&v, column[c], sizeof v);
        return v;
    }
    simd::Int first_lanes() const { return std::bit_cast<simd::Int>(first(kLane)); }
    // Drops the first n entries (n is kLanes, or all of them).
    void drop(int n) {
        count -= n;
        if (count > 0)
            for (auto& c : column) std::memcpy(c, c + simd::kLanes, sizeof(simd::Float));
    }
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

    // What a MIP packet leaves for the next one in its row of a tile: per lane, where on
    // its ray its maximum lies.
    struct RowNeighbour {
        int x1 = -1, y0 = -1;  // the packet's end along x and its first row
        simd::Float t_best{};
        simd::Mask hit{};  // lanes whose ray met the volume
    };

    // Traces the pixels [x0, x1) x [y0, y1), at most kBlockX x kBlockY of them, into
    // `image`: as one packet of rays in lock-step where the mode has a packet integrator
    // for this filter, else ray by ray. A packet counts the samples it evaluates in its
    // open lanes, also those that a single ray would step over because another lane's
    // brick kept the packet sampling. `left` holds what the block that this thread
    // traced before it left for the next one (a tile's blocks go row by row, left to
    // right).
    void trace_block(int x0, int y0, int x1, int y1, Image& image, RenderStats& stats,
                     RowNeighbour& left) const {
        static_assert(simd::kLanes == kBlockX * kBlockY);
        Pixel pixels[simd::kLanes];
        const bool packets = uses_packets();
        if constexpr (kPacketFilter) {
            if (packets) {
                Packet p = packet(x0, y0, x1, y1, stats);
                if (f_.scene.mode == RenderMode::Mip)
                    mip(p, x0, y0, x1, left, pixels, stats);
                else if (f_.scene.mode == RenderMode::Isosurface)
                    isosurface(p, pixels, stats);
                else if (needs_gradient(f_.scene.shading))
                    composite<true>(p, pixels, stats);
                else
                    composite<false>(p, pixels, stats);
            }
        }
        if (!packets)
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x)
                    pixels[(y - y0) * kBlockX + (x - x0)] = trace(x, y, stats);
        store(pixels, x0, y0, x1, y1, image);
    }
    // Writes the pixels [x0, x1) x [y0, y1) of a block, lane by lane as in Packet.
    static void store(const Pixel pixels[], int x0, int y0, int x1, int y1,
                      Image& image) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const Pixel& pixel = pixels[(y - y0) * kBlockX + (x - x0)];
                image.at(x, y) = pixel.color;
                if (image.has_depth()) image.depth(x, y) = pixel.depth;
            }
    }

    // A packet's pixels along x and y: 4 x 4 with sixteen lanes, 4 x 2 with eight.
    static constexpr int kBlockX = 4, kBlockY = simd::kLanes / kBlockX;
    // The lane of the last pixel in the row of `lane`.
    static constexpr int last_in_row(int lane) { return lane | (kBlockX - 1); }

  private:
    // A ray clipped to the box, in index space, parametrised by world distance t.
    struct Segment {
        Vec3f origin, direction;
        Vec3f to_eye;  // world space, unit length
        float t_enter, t_exit;
        Vec3f at(float t) const { return origin + direction * t; }
    };

    // Packets of rays exist for MIP, compositing and isosurfaces with a filter that
    // samples kLanes positions at once. Per-lane work that is rare or branchy (shading,
    // bisection) calls the single-ray code lane by lane.
    static constexpr bool kPacketFilter = requires(const Filter& filter, simd::Float v) {
        filter(v, v, v);
    };
    // The filter's packet sample at (x, y, z), needed in the lanes `lanes` only: a filter
    // that can tell (CubicFilter) spares the others its slow path.
    [[gnu::always_inline]] simd::Float sample(simd::Float x, simd::Float y, simd::Float z,
                                              simd::Mask lanes) const {
        if constexpr (requires { filter_(x, y, z, lanes); })
            return filter_(x, y, z, lanes);
        else
            return filter_(x, y, z);
    }
    bool uses_packets() const {
        switch (f_.scene.mode) {
            case RenderMode::Mip:
            case RenderMode::Composite:
            case RenderMode::Isosurface:
                return kPacketFilter && f_.packet_offsets_fit;
            default:
                return false;
        }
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

    // kLanes rays, lane i through pixel (x0 + i % 4, y0 + i / 4). Lane i takes the n[i]
    // samples of its ray, t0[i] + j step for j < n[i] as on the ray's own Segment, at the
    // packet's steps k = k0[i] + j; lanes outside the image or missing the volume have
    // n = 0 (and a ray that stays at the origin). A lane starts at the step that puts its
    // samples on the same planes t = const as the other lanes' (but for the jitter), not
    // at its own first sample: the rays enter the volume at different depths, and taken
    // from their entries on, a packet's tri-cubic samples at one step lay seven or more
    // cells apart along an axis in the comparison views, five or more along y in 39-61%
    // of them; on common planes they lie within three cells of one another (MIP views),
    // and SharedFootprint reads their tri-cubic footprints at once. The brick tests look
    // for a lane that starts later at its first sample (sample_at()). Against lanes that
    // start at their own first samples (Zen 5, comparison views, 256^3 / CT head, with
    // SharedFootprint): tri-cubic MIP 1.08x / 1.09x as fast, compositing 1.08x / 1.08x,
    // isosurfaces 1.05x / 1.09x; tri-linear MIP 1.02x / 1.03x, compositing 1.00x /
    // 1.05x unshaded and 1.03x / 1.03x with Phong, isosurfaces 1.00x / 1.02x.
    struct Packet {
        simd::Float ox, oy, oz;  // origin, index space
        simd::Float dx, dy, dz;  // direction, index space per world unit
        simd::Float t0, t_enter, t_exit;
        simd::Int k0, n;
        simd::Int k_end;       // k0 + n
        simd::Float k0_steps;  // k0 as a float
        int n_max = 0;         // the packet's steps: the largest k_end
        int last_start = 0;    // the largest k0
        // Samples per voxel along each axis (0 along an axis the lane does not advance on).
        simd::Float samples_x, samples_y, samples_z;
        simd::Vec3 to_eye;

        void position(simd::Float t, simd::Float& x, simd::Float& y,
                      simd::Float& z) const {
            x = ox + dx * t, y = oy + dy * t, z = oz + dz * t;
        }
        // The lanes that take a sample at step k.
        simd::Mask takes(int k) const {
            return (k0 <= simd::splat(k)) & (simd::splat(k) < k_end);
        }
        // The lanes that start after step k.
        simd::Mask starts_after(int k) const { return simd::splat(k) < k0; }
        // The first step at which one of `lanes` starts, or n_max if none is set.
        int first_start(simd::Mask lanes) const {
            using namespace simd;
            return any(lanes) ? min_lane(select(lanes, k0, splat(n_max))) : n_max;
        }
        // The Segment of lane i, for the code that goes lane by lane.
        Segment segment(int i) const {
            return {{ox[i], oy[i], oz[i]},
                    {dx[i], dy[i], dz[i]},
                    {to_eye.x[i], to_eye.y[i], to_eye.z[i]},
                    t_enter[i],
                    t_exit[i]};
        }
    };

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
        Packet p;
        // Lanes that miss hold a ray at the origin, which samples nothing.
        auto kept = [hit](Float v) { return select(hit, v, splat(0.f)); };
        p.ox = kept(origin.x), p.oy = kept(origin.y), p.oz = kept(origin.z);
        p.dx = kept(direction.x), p.dy = kept(direction.y), p.dz = kept(direction.z);
        p.to_eye = {kept(to_eye_x), kept(to_eye_y), kept(to_eye_z)};
        p.t_enter = kept(t_enter), p.t_exit = kept(t_exit);
        Float jitter = splat(0.f);
        if (f_.scene.sampling.jitter)
            for (int lane = 0; lane < kLanes; ++lane)
                jitter[lane] = pixel_hash(px[lane], py[lane]);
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

    // Where the lanes at (x, y, z) are in a cell grid (clamped to it, as in march()).
    struct CellPosition {
        simd::Int x, y, z;
    };
    [[gnu::always_inline]] static CellPosition cell_position(const CellGrid& grid,
                                                             simd::Float x, simd::Float y,
                                                             simd::Float z) {
        auto along = [&grid](simd::Float c, int count) {
            return simd::to_int(
                simd::min(simd::max(c * (1.f / grid.size), simd::splat(0.f)),
                          simd::splat(float(count - 1))));
        };
        return {along(x, grid.dims.x), along(y, grid.dims.y), along(z, grid.dims.z)};
    }
    [[gnu::always_inline]] static simd::Int cell_index(const CellGrid& grid,
                                                       const CellPosition& c) {
        return c.x + grid.dims.x * (c.y + grid.dims.y * c.z);
    }

    // Step k of every lane of a packet: its distance along the ray and position. A lane
    // that starts later lies at its first sample, where the brick tests look for it (and
    // one that has ended beyond its last).
    struct PacketSample {
        simd::Float t, x, y, z;
    };
    [[gnu::always_inline]] PacketSample sample_at(const Packet& p, int k) const {
        PacketSample s;
        // The whole numbers k - k0 are exact as floats.
        simd::Float j = float(k) - p.k0_steps;
        if (k < p.last_start) j = simd::max(j, simd::splat(0.f));
        s.t = p.t0 + j * f_.step;
        p.position(s.t, s.x, s.y, s.z);
        return s;
    }
    // The brick of each lane of a sample.
    struct PacketBrick {
        CellPosition cell;
        simd::Int index;
    };
    [[gnu::always_inline]] PacketBrick brick_at(const PacketSample& s) const {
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
        // Negative counts (rounding put the sample beyond the face) are none.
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
        before = select(open & (before > 0.f), before, splat(kInfinity));
        float skip = min_lane(before);
        if (skip >= float(p.n_max - k)) return p.n_max;
        return k + std::max(1, int(std::ceil(skip)));
    }

    // Asks the caches for the voxels of sample k of a packet, some samples before it is
    // taken: in the lanes kPrefetchLanes, spread over the packet's rows and columns, the
    // rows along x of the cell's four corners, and with kGradientRows also the other
    // eight rows that the voxel gradient reads (GradientField::interpolate(voxels, ...)
    // reads the rows y - 1 .. y + 2 by z - 1 .. z + 2 but the four outer corners). A
    // packet's lanes cross new rows of voxels every sample or two, each a new cache
    // line that no other packet has read for a while, and the filter waits for them.
    // The rows of the other lanes lie mostly between those of these, or are those
    // of the samples before and after.
    template <bool kGradientRows = false>
    [[gnu::always_inline]] void prefetch(const Packet& p, int k) const {
        using namespace simd;
        const PacketSample s = sample_at(p, k);
        const Grid& g = f_.voxels;
        const Int offset =
            g.linear_cell(g.clamped(s.x, 0), 0) +
            g.linear_cell(g.clamped(s.y, 1), 1) * std::int32_t(g.stride_y) +
            g.linear_cell(g.clamped(s.z, 2), 2) * std::int32_t(g.stride_z);
        const std::ptrdiff_t dy = g.upper_corner(1), dz = g.upper_corner(2);
        // The outer rows of a cell at the border of the volume lie outside it: the
        // addresses are hints, never read, so they are formed as integers.
        const auto voxels = reinterpret_cast<std::uintptr_t>(filter_.data());
        constexpr std::ptrdiff_t kSize = sizeof(*filter_.data());
        for (int lane : kPrefetchLanes) {
            const std::uintptr_t cell = voxels + std::uintptr_t(offset[lane] * kSize);
            auto row = [cell](std::ptrdiff_t along) {
                __builtin_prefetch(
                    reinterpret_cast<const void*>(cell + std::uintptr_t(along * kSize)));
            };
            row(0), row(dy), row(dz), row(dz + dy);
            if constexpr (kGradientRows) {
                row(-dz), row(-dz + dy), row(2 * dz), row(2 * dz + dy);
                row(-dy), row(dz - dy), row(2 * dy), row(dz + 2 * dy);
            }
        }
    }
    // The lanes whose rows prefetch() asks for: the diagonal of 4 x 4 lanes; the corners
    // of 4 x 2, which were 1.01-1.11x as fast as its diagonal (0 and 5) in the comparison
    // views; all of 4 x 1.
    static constexpr std::array<int, 4> kPrefetchLanes =
        simd::kLanes == 16  ? std::array{0, 5, 10, 15}
        : simd::kLanes == 8 ? std::array{0, 3, 4, 7}
                            : std::array{0, 1, 2, 3};
    // Samples ahead. Sixteen lanes: 4 was slower, 12, 16 and 24 no faster (MIP frames of
    // both volumes). Eight lanes, whose samples take half as long: 12 was 0.98-1.08x as
    // fast as 8, 16 0.91-1.01x as 12.
    static constexpr int kPrefetchAhead = simd::kLanes == 16 ? 8 : 12;

    // The code of each lane's cell of sample s in `codes`, Bits bits per cell
    // (BrickClassification::cells, for bricks of 4^3 cells).
    template <int Bits>
    [[gnu::always_inline]] simd::Int cell_code(const PacketSample& s,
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
        const Int word_index = (2 * Bits) * brick + (bit >> 5);
        std::memcpy(at, &word_index, sizeof at);
        Int word;
        load_lane_words<std::uint32_t>(codes, at, &word);
        return (word >> (bit & 31)) & ((1 << Bits) - 1);
    }
    // The `open` lanes of sample s whose cell can reconstruct to a visible value.
    [[gnu::always_inline]] simd::Mask in_visible_cell(const PacketSample& s,
                                                      simd::Mask open) const {
        return open & (cell_code<1>(s, f_.bricks->cells.data()) != 0);
    }

    // Samples per brick test in mip(). Sixteen lanes in stacks of four packets (Zen 5,
    // comparison views, 5 processes): 8 instead of 4 1.04x / 1.04x (256^3 / CT head), 6,
    // 12 and 16 instead of 8 0.99-1.01x; four lanes (SSE2, the same machine) 8 instead of
    // 4 1.03x / 1.02x. Eight lanes (Zen 3, before the stacks): 2 and 8 instead of 4
    // 0.88-0.99x.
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
            load_lanes(c.reaching_distance.data(),
                       level * std::int32_t(c.brick_max.size()) + brick.index);
        return max(distance - 1.f, splat(0.f));
    }

    // A lower bound on each lane's maximum: one sample of its own ray, the one nearest to
    // where the packet to its left in the row found the maximum of the pixel beside it
    // (neighbouring rays mostly meet their brightest structure at the same depth), or
    // the middle sample where that packet was not traced or its ray missed the volume.
    simd::Float mip_bound(const Packet& p, int x0, int y0, const RowNeighbour& left,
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
        Float x, y, z;
        p.position(p.t0 + k * f_.step, x, y, z);
        const Mask hit = p.n > 0;
        taken -= hit;
        return select(hit, sample(x, y, z, hit), splat(-kInfinity));
    }

    // MIP of a packet, front to back, until each lane reaches the volume's maximum. The
    // packet steps over the bricks whose maximum none of its open lanes can exceed, or
    // that lie below a lane's lower bound (mip_bound()): such a brick can neither hold
    // the ray's maximum nor reach it first, so the result is that of the sweep without
    // the bound. The packet's pixels are [x0, x1) x [y0, ...); it leaves the depths of
    // its maxima in `left` for the next packet of the row.
    void mip(const Packet& p, int x0, int y0, int x1, RowNeighbour& left, Pixel out[],
             RenderStats& stats) const {
        mip_packets<1>(&p, x0, &y0, x1, &left, &out, stats);
    }
    // Count packets in turns: step(packets[i], rays[i]) for each ray still busy, until none
    // is; a step says whether its ray goes on.
    template <int Count, typename Ray, typename Step>
    [[gnu::always_inline]] static void take_turns(const Packet* packets, Ray* rays,
                                                  Step&& step) {
        for (bool any_busy = true; any_busy;) {
            any_busy = false;
            for (int i = 0; i < Count; ++i)
                if (rays[i].busy) any_busy |= (rays[i].busy = step(packets[i], rays[i]));
        }
    }
    // MIP of Count packets at once, the pixels [x0, x1) x [y0[i], ...) of packet i: each
    // turn takes one step (a brick test and a hop, or a run of samples) of each packet
    // still open, so that one packet's loads overlap the other's waits.
    template <int Count>
    void mip_packets(const Packet* p, int x0, const int* y0, int x1, RowNeighbour* left,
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
            m[i].best = splat(-kInfinity), m[i].t_best = p[i].t0, m[i].taken = splat(0);
            m[i].bound = mip_bound(p[i], x0, y0[i], left[i], m[i].taken);
            m[i].k = 0, m[i].busy = true;
        }
        const Float top = splat(f_.range.max);
        auto step = [&](const Packet& p, Ray& m) __attribute__((always_inline)) {
            if (m.k >= p.n_max) return false;
            const int k = m.k;
            const Mask unfinished = m.best < top;
            const Mask open = p.takes(k) & unfinished, tested = open | p.starts_after(k);
            if (none(tested)) return false;
            PacketSample s = sample_at(p, k);
            PacketBrick brick = brick_at(s);
            Float brick_max = load_lanes(f_.bricks->brick_max.data(), brick.index);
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
            left[i] = {x1, y0[i], m[i].t_best, p[i].n > 0};
            for (int lane = 0; lane < kLanes; ++lane) {
                stats.samples += std::uint64_t(m[i].taken[lane]);
                if (p[i].n[lane] > 0)
                    out[i][lane] = {
                        map_value(m[i].best[lane], f_.scene.mip.use_transfer_function),
                        m[i].t_best[lane]};
            }
        }
    }

  public:
    // MIP, compositing and isosurfaces trace the four packets of a block (4 x 4, 4 x 8 or
    // 4 x 16 pixels with four, eight or sixteen lanes) in one loop (mip_packets<4>,
    // composite_packets<4>, isosurface_packets<4>), so that one packet's loads overlap
    // the others' waits. Isosurfaces, sixteen lanes (Zen 5, 5 processes): four instead of
    // one 1.22x / 1.22x tri-linear, 1.09x / 1.08x tri-cubic (256^3 / CT head). Eight
    // lanes (Zen 3), two packets instead of one after the other: MIP 1.04-1.15x (256^3)
    // and 1.04-1.08x (CT head) in the comparison views (three runs of 4-6 rounds,
    // swapped turns), compositing 1.20x / 1.10x unshaded and 1.05x / 1.02x with Phong
    // (256^3 / CT head; medians of 5 processes alternating frames between the two); four
    // instead of two 1.01-1.04x in the six views (8 processes). Sixteen lanes (Zen 5, 5
    // processes each): four instead of one MIP 1.05x / 1.10x, compositing 1.19x / 1.18x
    // unshaded and 1.09x / 1.08x with Phong; four instead of two 1.00-1.02x. Four lanes
    // (SSE2, the same machine): four instead of one MIP 1.08x / 1.14x, compositing
    // 1.20x / 1.18x unshaded and 1.08x / 1.09x with Phong.
    static constexpr int kStack = 4;
    // Traces the pixels [x0, x1) x [y0, y1), at most kBlockX x Count kBlockY of them, as
    // one packet per kBlockY rows, all at once (else block by block: trace_block()).
    // left[i] holds what the block to the left left for packet i (MIP).
    template <int Count = kStack>
    void trace_stack(int x0, int y0, int x1, int y1, Image& image, RenderStats& stats,
                     RowNeighbour left[]) const {
        if constexpr (Count == 1) {
            trace_block(x0, y0, x1, y1, image, stats, left[0]);
        } else {
            if (!uses_packets()) {
                for (int y = y0; y < y1; y += kBlockY)
                    trace_block(x0, y, x1, std::min(y + kBlockY, y1), image, stats,
                                left[0]);
                return;
            }
            if (y0 + (Count - 1) * kBlockY >= y1)
                return trace_stack<Count - 1>(x0, y0, x1, y1, image, stats, left);
            Pixel pixels[Count][simd::kLanes];
            Packet p[Count];
            int ys[Count];
            Pixel* outs[Count];
            for (int i = 0; i < Count; ++i) {
                ys[i] = y0 + i * kBlockY;
                p[i] = packet(x0, ys[i], x1, std::min(ys[i] + kBlockY, y1), stats);
                outs[i] = pixels[i];
            }
            if (f_.scene.mode == RenderMode::Mip)
                mip_packets<Count>(p, x0, ys, x1, left, outs, stats);
            else if (f_.scene.mode == RenderMode::Isosurface)
                isosurface_packets<Count>(p, outs, stats);
            else if (needs_gradient(f_.scene.shading))
                composite_packets<true, Count>(p, outs, stats);
            else
                composite_packets<false, Count>(p, outs, stats);
            for (int i = 0; i < Count; ++i)
                store(pixels[i], x0, ys[i], x1, std::min(ys[i] + kBlockY, y1), image);
        }
    }

  private:
    // Front-to-back compositing of a packet. Where no open lane lies in a brick that the
    // transfer function leaves visible, the packet steps out of the clear cube of bricks
    // around them. It tests the bricks only after a pair of samples that composited
    // nothing: within matter the test would find a visible brick, and evaluating a
    // sample that a brick makes transparent composites nothing. It takes two samples at
    // a time: their reconstructions do not depend on each other, so the latencies of
    // their loads overlap; the second is composited behind the first.
    template <bool kUsesGradient>
    void composite(const Packet& p, Pixel out[], RenderStats& stats) const {
        composite_packets<kUsesGradient, 1>(&p, &out, stats);
    }
    // composite() of Count packets at once: each turn takes one step (a brick test and a
    // hop, or a pair of samples) of each packet still open, as mip_packets() does.
    template <bool kUsesGradient, int Count>
    [[gnu::noinline]] void composite_packets(const Packet* packets, Pixel* const* out,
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
        };
        Ray rays[Count];
        for (Ray& ray : rays) {
            ray.r = ray.g = ray.b = ray.a = splat(0.f), ray.depth = splat(kInfinity);
            ray.taken = splat(0), ray.in_matter = false, ray.k = 0, ray.busy = true;
        }
        // The transfer function's entry for each lane of sample s (as good as any in the
        // lanes outside `lanes`).
        auto entries_at = [&](const PacketSample& s, Mask lanes, Float entry[4])
            __attribute__((always_inline)) {
            f_.lut.corrected_entries(f_.lut.index(sample(s.x, s.y, s.z, lanes)), entry);
        };
        // Composites sample s with table entries `entry` in the lanes `open`; returns
        // the lanes it composited.
        auto accumulate = [&](const Packet& p, Ray& ray, const PacketSample& s,
                              const Float entry[4], Mask open)
            __attribute__((always_inline)) {
            Float cr = entry[0], cg = entry[1], cb = entry[2], alpha = entry[3];
            Mask take = open & (alpha > 0.f);
            if (none(take)) return take;
            const bool waits = queues && !all(take);
            if (kUsesGradient && !waits) {
                if (ray.queue.count > 0)
                    shade_queued(ray.queue, ray.queue.count, p, ray.r, ray.g, ray.b);
                shade_packet(s, take, cr, cg, cb, alpha, p);
            }
            Float w = select(take, (1.f - ray.a) * alpha, splat(0.f));
            ray.depth = select(take & (ray.a == 0.f), s.t, ray.depth);
            ray.a += w;
            if (waits) {
                ray.queue.push(take, {s.x, s.y, s.z}, {cr, cg, cb}, w);
                if (ray.queue.count >= kLanes)
                    shade_queued(ray.queue, kLanes, p, ray.r, ray.g, ray.b);
            } else {
                ray.r += w * cr, ray.g += w * cg, ray.b += w * cb;
            }
            return take;
        };
        auto step = [&](const Packet& p, Ray& ray) __attribute__((always_inline)) {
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
            if (!ray.in_matter) {
                PacketBrick brick = brick_at(s);
                Float distance =
                    load_lanes(f_.bricks->clear_distance.data(), brick.index);
                const Mask tested = open | later;
                const Mask visible = tested & (distance == 0.f);
                if (none(open & visible)) {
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
                    ray.k = k + 2;
                    return true;
                }
            }
            ray.taken -= open;  // a set lane is -1
            prefetch<kUsesGradient>(p, k + kPrefetchAhead);
            Float entry[4];
            entries_at(s, open, entry);
            if (k + 1 == p.n_max) {
                accumulate(p, ray, s, entry, open);
                return false;
            }
            PacketSample next = sample_at(p, k + 1);
            Float next_entry[4];
            entries_at(next, next_lanes, next_entry);
            Mask composited = accumulate(p, ray, s, entry, open);
            Mask next_open = p.takes(k + 1) & (ray.a < threshold);
            ray.taken -= next_open;
            composited |= accumulate(p, ray, next, next_entry, next_open);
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
              f_.gradients->interpolate(filter_.data(), first(Q::kX), first(Q::kY),
                                        first(Q::kZ), entries),
              {permute(p.to_eye.x, lane), permute(p.to_eye.y, lane),
               permute(p.to_eye.z, lane)});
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
                  f_.gradients->interpolate(filter_.data(), s.x, s.y, s.z, take),
                  p.to_eye);
            cr = color.x, cg = color.y, cb = color.z;
            return;
        }
        simd::Int i = f_.lut.index(sample(s.x, s.y, s.z, take));
        for (int lane = 0; lane < simd::kLanes; ++lane) {
            if (!take[lane]) continue;
            Rgb color;
            float lane_alpha = alpha[lane];
            shade_sample({s.x[lane], s.y[lane], s.z[lane]}, i[lane],
                         p.segment(lane).to_eye, color, lane_alpha);
            cr[lane] = color.r, cg[lane] = color.g, cb[lane] = color.b;
            alpha[lane] = lane_alpha;
        }
    }

    // The first crossing of the iso value in each lane of a packet, refined by bisection
    // of all found lanes at once. A lane steps over a brick wholly on the side of the iso
    // value that it is already on, as in the single-ray isosurface().
    void isosurface(const Packet& p, Pixel out[], RenderStats& stats) const {
        isosurface_packets<1>(&p, &out, stats);
    }
    // isosurface() of Count packets at once: each turn takes one step (a brick test and
    // a hop, or a sample) of each packet still searching, as mip_packets() does.
    template <int Count>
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
        auto step = [&](const Packet& p, Ray& r) __attribute__((always_inline)) {
            const int k = r.k;
            if (k >= p.n_max) return false;
            const Mask open = p.takes(k) & ~r.found, later = p.starts_after(k);
            if (none(open)) {
                r.k = p.first_start(later);
                return true;
            }
            PacketSample s = sample_at(p, k);
            PacketBrick brick = brick_at(s);
            Float side = load_lanes(f_.bricks->iso_side.data(), brick.index);
            Mask same_side =
                (side != 0.f) & (~r.started | ((r.d_prev < 0.f) == (side < 0.f)));
            const Mask tested = open | later, searching = tested & ~same_side;
            if (none(open & searching)) {
                // Every open lane is in a brick on its side, which is the brick's side;
                // up to the first lane that starts later in a brick that is not.
                Float distance = select(
                    side < 0.f, load_lanes(f_.bricks->below_distance.data(), brick.index),
                    load_lanes(f_.bricks->above_distance.data(), brick.index));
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
                const Int code = cell_code<2>(s, f_.bricks->cells.data());
                below |= spanned & ((code & BrickClassification::kIsoBelow) != 0);
                spanned &= (code & BrickClassification::kIsoSpanned) != 0;
            }
            if (none(open & spanned)) {
                d = select(below, splat(-1.f), splat(1.f));
            } else {
                prefetch(p, k + kPrefetchAhead);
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
        shade(shading, color, f_.gradients->interpolate(filter_.data(), x, y, z, found),
              p.to_eye);
        for (int lane = 0; lane < kLanes; ++lane)
            if (found[lane])
                out[lane] = {{color.x[lane], color.y[lane], color.z[lane], 1.f}, t[lane]};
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
    int sample_count(const Segment& s, float t0) const {
        return t0 > s.t_exit ? 0 : int((s.t_exit - t0) / f_.step) + 1;
    }
    simd::Int sample_count(simd::Float t0, simd::Float t_exit) const {
        return simd::select(t0 > t_exit, simd::splat(0),
                            simd::to_int((t_exit - t0) / f_.step) + 1);
    }

    // Walks the bricks the segment crosses front to back (Amanatides & Woo) and calls
    // visit(brick, k_begin, k_end) for the samples k_begin <= k < k_end of the n at
    // t0 + k step that lie in each, until visit returns false. Rounding may put a sample
    // close to a face into either brick; the bricks' apron covers both.
    template <typename Visit>
    void march(const Segment& s, float t0, int n, Visit&& visit) const {
        if (n == 0) return;
        const Vec3i bricks = f_.grid->bricks();
        const float size = float(f_.grid->brick_size());
        const int stride[3] = {1, bricks.x, bricks.x * bricks.y};
        Vec3f p = s.at(t0);
        int b[3], step[3], brick = 0;
        float t_next[3], t_delta[3];
        for (int a = 0; a < 3; ++a) {
            b[a] = std::clamp(int(std::floor(p[a] / size)), 0, bricks[a] - 1);
            float d = s.direction[a];
            step[a] = d > 0.f ? 1 : (d < 0.f ? -1 : 0);
            float face = float(b[a] + (step[a] > 0)) * size;
            t_next[a] = (face - s.origin[a]) / d;
            t_delta[a] = size / std::abs(d);
            // Beyond the outermost faces lies nothing to step into: positions there are
            // clamped into the outermost bricks.
            int beyond = b[a] + step[a];
            if (step[a] == 0 || beyond < 0 || beyond >= bricks[a]) t_next[a] = kInfinity;
            brick += b[a] * stride[a];
        }
        const float inv_step = 1.f / f_.step;
        for (int k = 0;;) {
            int a = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2)
                                          : (t_next[1] < t_next[2] ? 1 : 2);
            float before = (t_next[a] - t0) * inv_step;  // samples before the next face
            int k_end = before >= float(n) ? n : std::max(k, int(std::ceil(before)));
            if (k_end > k) {
                if (!visit(brick, k, k_end)) return;
                k = k_end;
            }
            if (k >= n) return;
            b[a] += step[a];
            brick += step[a] * stride[a];
            int beyond = b[a] + step[a];
            t_next[a] =
                beyond < 0 || beyond >= bricks[a] ? kInfinity : t_next[a] + t_delta[a];
        }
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

    // MIP visits the bricks a ray crosses brightest first: front to back, a ray samples
    // every brick in front of its brightest one, while brightest first, one sample as
    // bright as the next brick's bound settles the pixel. A few rounds of selection find
    // the bright bricks; the rest are swept in order against the running maximum, which
    // keeps the cost linear where many bricks are alike. The result is that of a front
    // to back sweep: the maximum, at the first sample that reaches it.
    Pixel mip(const Segment& s, float t0, RenderStats& stats) const {
        int n = sample_count(s, t0);
        if (n == 0) return {};
        struct Span {
            float max;
            int k0, k1;
        };
        thread_local std::vector<Span> spans;
        spans.clear();
        march(s, t0, n, [&](int brick, int k0, int k1) {
            spans.push_back({f_.bricks->brick_max[std::size_t(brick)], k0, k1});
            return true;
        });
        float best = -kInfinity;
        int k_best = 0;
        std::uint64_t taken = 0;
        // Whether the samples of `span` can raise the maximum or reach it earlier;
        // nothing exceeds the volume's maximum.
        auto can_change = [&](const Span& span) {
            if (span.max > best) return best < f_.range.max || span.k0 < k_best;
            return span.max == best && span.k0 < k_best;
        };
        auto take = [&](const Span& span) {
            for (int k = span.k0; k < span.k1; ++k) {
                float v = filter_(s.at(t0 + float(k) * f_.step));
                if (v > best || (v == best && k < k_best)) best = v, k_best = k;
            }
            taken += std::uint64_t(span.k1 - span.k0);
        };
        auto finish = [&]() -> Pixel {
            stats.samples += taken;
            return {map_value(best, f_.scene.mip.use_transfer_function),
                    t0 + float(k_best) * f_.step};
        };
        constexpr int kSelections = 4;
        std::size_t remaining = spans.size();
        for (int round = 0; round < kSelections && remaining > 0; ++round) {
            std::size_t brightest = 0;
            for (std::size_t i = 1; i < remaining; ++i)
                if (spans[i].max > spans[brightest].max) brightest = i;
            Span span = spans[brightest];
            // Keep the unvisited spans in front, in their order along the ray.
            spans.erase(spans.begin() + std::ptrdiff_t(brightest));
            --remaining;
            if (span.max < best) return finish();  // and so is every other span
            if (can_change(span)) take(span);
        }
        for (std::size_t i = 0; i < remaining; ++i)
            if (can_change(spans[i])) take(spans[i]);
        return finish();
    }

    // The colour and opacity of a composited sample at p whose value has table entry i:
    // the entry's colour shaded with the gradient at p, and where an enhancement is on,
    // its opacity modulated and corrected for the step (`alpha` holds the corrected
    // opacity of the entry on entry).
    void shade_sample(Vec3f p, int i, Vec3f to_eye, Rgb& color, float& alpha) const {
        const ShadingSettings& shading = f_.scene.shading;
        Vec3f g = gradient(p);
        if (shading.boundary.enabled || shading.silhouette.enabled)
            alpha = correct_opacity(
                std::min(f_.lut.entry(i).a *
                             enhancement_factor(shading, g, f_.max_gradient, to_eye),
                         1.f),
                f_.step_ratio);
        color = shade(shading, f_.lut.entry(i).rgb(), g, to_eye);
    }

    template <bool kUsesGradient>
    Pixel composite(const Segment& s, float t0, RenderStats& stats) const {
        float threshold = f_.scene.sampling.early_termination;
        Pixel out;
        std::uint64_t taken = 0;
        march(s, t0, sample_count(s, t0), [&](int brick, int k0, int k1) {
            if (!f_.bricks->visible[std::size_t(brick)]) return true;
            for (int k = k0; k < k1; ++k) {
                if (out.color.a >= threshold) return false;
                ++taken;
                float t = t0 + k * f_.step;
                Vec3f p = s.at(t);
                int i = f_.lut.index(filter_(p));
                float alpha = f_.lut.corrected_alpha(i);
                if (alpha <= 0.f) continue;
                Rgb color = f_.lut.entry(i).rgb();
                if constexpr (kUsesGradient) shade_sample(p, i, s.to_eye, color, alpha);
                accumulate(out, t, color, alpha);
            }
            return true;
        });
        stats.samples += taken;
        return out;
    }

    Pixel composite_2d(const Segment& s, float t0, RenderStats& stats) const {
        const ShadingSettings& shading = f_.scene.shading;
        float threshold = f_.scene.sampling.early_termination;
        Pixel out;
        std::uint64_t taken = 0;
        march(s, t0, sample_count(s, t0), [&](int brick, int k0, int k1) {
            if (!f_.bricks->visible[std::size_t(brick)]) return true;
            for (int k = k0; k < k1; ++k) {
                if (out.color.a >= threshold) return false;
                ++taken;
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
            return true;
        });
        stats.samples += taken;
        return out;
    }

    Pixel isosurface(const Segment& s, float t0, RenderStats& stats) const {
        const float iso = *f_.scene.iso.value;
        float t_prev = 0.f, d_prev = 0.f;
        bool started = false;  // whether t_prev, d_prev hold a sample
        std::optional<float> hit;
        march(s, t0, sample_count(s, t0), [&](int brick, int k0, int k1) {
            // A brick wholly on one side of the iso value, the side the ray is already
            // on, holds no crossing: only the sign of its last sample matters.
            int side = f_.bricks->iso_side[std::size_t(brick)];
            if (side != 0 && (!started || (d_prev < 0.f) == (side < 0))) {
                started = true;
                t_prev = t0 + (k1 - 1) * f_.step, d_prev = float(side);
                return true;
            }
            for (int k = k0; k < k1; ++k) {
                float t = t0 + k * f_.step;
                float d = filter_(s.at(t)) - iso;
                ++stats.samples;
                if (d == 0.f) {
                    hit = t;
                    return false;
                }
                if (started && (d < 0.f) != (d_prev < 0.f)) {
                    hit = bisect(s, t_prev, d_prev, t, stats);
                    return false;
                }
                started = true;
                t_prev = t, d_prev = d;
            }
            return true;
        });
        return hit ? surface(s, *hit) : Pixel{};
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
        if (!needs_gradient(shading)) return {premultiplied(f_.scene.iso.color, 1.f), t};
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
    // From the centre of the image out: the volume, where the work is, is in the middle,
    // so the tiles taken last are the cheap ones of the border and the threads finish
    // close together.
    std::vector<int> order(static_cast<std::size_t>(tile_count));
    std::iota(order.begin(), order.end(), 0);
    auto from_centre = [&](int tile) {
        float dx = float(tile % tiles_x) - 0.5f * float(tiles_x - 1),
              dy = float(tile / tiles_x) - 0.5f * float(tiles_y - 1);
        return dx * dx + dy * dy;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return from_centre(a) < from_centre(b); });
    std::atomic<int> next_tile{0};
    int threads = options.threads > 0 ? options.threads : default_thread_count();
    threads = std::min(threads, tile_count);
    std::vector<RenderStats> per_thread(threads);
    ThreadPool::shared().run(threads, [&](int thread) {
        // Counted on the worker's own stack: the per-thread results share a cache line,
        // and counting into them directly cost two threads 15-20% of their speed.
        RenderStats stats;
        typename Tracer<Filter>::RowNeighbour left[Tracer<Filter>::kStack];
        for (int next; (next = next_tile++) < tile_count;) {
            const int tile = order[std::size_t(next)];
            if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
                stats.cancelled = true;
                break;
            }
            int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
            int x1 = std::min(x0 + kTileSize, image.width());
            int y1 = std::min(y0 + kTileSize, image.height());
            constexpr int kBlockX = Tracer<Filter>::kBlockX,
                          kRows = Tracer<Filter>::kStack * Tracer<Filter>::kBlockY;
            for (int y = y0; y < y1; y += kRows)
                for (int x = x0; x < x1; x += kBlockX)
                    tracer.trace_stack(x, y, std::min(x + kBlockX, x1),
                                       std::min(y + kRows, y1), image, stats, left);
        }
        per_thread[std::size_t(thread)] = stats;
    });
    for (const RenderStats& s : per_thread) {
        total.rays += s.rays;
        total.samples += s.samples;
        total.cancelled |= s.cancelled;
    }
    // The tiles left untraced were never written.
    if (total.cancelled) image.fill(Rgba{});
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

// What the frame classifies the bricks by: its grid, mode, and the visible table entries
// (composite, 2D) or the iso value.
BrickClassification classification_key(const Frame& frame) {
    BrickClassification key;
    key.grid = frame.grid;
    key.mode = frame.scene.mode;
    auto count = [&key](int entries, auto visible) {
        key.visible_before.assign(std::size_t(entries) + 1, 0);
        for (int i = 0; i < entries; ++i)
            key.visible_before[std::size_t(i) + 1] =
                key.visible_before[std::size_t(i)] + visible(i);
    };
    if (key.mode == RenderMode::Isosurface) key.iso = *frame.scene.iso.value;
    if (key.mode == RenderMode::Composite)
        count(LookupTable1D::kSize,
              [&](int i) { return frame.lut.corrected_alpha(i) > 0.f; });
    if (key.mode == RenderMode::TransferFunction2D)
        count(LookupTable2D::kValues, [&](int i) {
            for (int j = 0; j < LookupTable2D::kGradients; ++j)
                if (frame.lut2d.entry(i, j).a > 0.f) return true;
            return false;
        });
    return key;
}

// Per brick what the frame's mode needs to know to step over it: whether the transfer
// function gives any value it holds some opacity (composite, 2D), its maximum (MIP), or
// on which side of the iso value it lies (isosurface); and the distance fields of the
// mode. `c` holds the key on entry.
void classify_bricks(const Frame& frame, BrickClassification& c) {
    auto range = [&frame](int brick) { return frame.grid->range(brick); };
    const Vec3i dims = frame.grid->bricks();
    const int bricks = frame.grid->brick_count();
    c.brick_grid = {dims, float(frame.grid->brick_size())};
    switch (c.mode) {
        case RenderMode::Mip: {
            c.brick_max.resize(std::size_t(bricks));
            for (int b = 0; b < bricks; ++b) c.brick_max[std::size_t(b)] = range(b).max;
            c.level_min = frame.range.min;
            c.level_width =
                (frame.range.max - frame.range.min) / BrickClassification::kMipLevels;
            // Level 0 is the volume's minimum, which every brick reaches.
            c.reaching_distance.assign(
                std::size_t(BrickClassification::kMipLevels) * std::size_t(bricks), 0);
            LargeArray<std::uint8_t> stop(static_cast<std::size_t>(bricks));
            for (int level = 1; level < BrickClassification::kMipLevels; ++level) {
                const float threshold = c.level_threshold(float(level));
                for (int b = 0; b < bricks; ++b)
                    stop[std::size_t(b)] = c.brick_max[std::size_t(b)] >= threshold;
                LargeArray<std::uint8_t> distance = brick_distances(dims, stop);
                std::copy(distance.begin(), distance.end(),
                          c.reaching_distance.begin() +
                              std::ptrdiff_t(level) * std::ptrdiff_t(bricks));
            }
            break;
        }
        case RenderMode::Isosurface: {
            c.iso_side.resize(std::size_t(bricks));
            for (int b = 0; b < bricks; ++b) {
                ValueRange r = range(b);
                c.iso_side[std::size_t(b)] = r.max < c.iso ? -1 : (r.min > c.iso ? 1 : 0);
            }
            LargeArray<std::uint8_t> stop(c.iso_side.size());
            for (int b = 0; b < bricks; ++b) stop[std::size_t(b)] = c.iso_side[b] != -1;
            c.below_distance = brick_distances(dims, stop);
            for (int b = 0; b < bricks; ++b) stop[std::size_t(b)] = c.iso_side[b] != 1;
            c.above_distance = brick_distances(dims, stop);
            break;
        }
        case RenderMode::Composite:
            c.visible = frame.grid->classify(
                [&](ValueRange r) { return frame.lut.entries(r); }, c.visible_before);
            c.clear_distance = brick_distances(dims, c.visible);
            break;
        case RenderMode::TransferFunction2D:
            c.visible = frame.grid->classify(
                [&](ValueRange r) { return frame.lut2d.value_entries(r); },
                c.visible_before);
            c.clear_distance = brick_distances(dims, c.visible);
            break;
        case RenderMode::Slicer:
            break;
    }
}

// Whether packets would tell the samples they need not reconstruct from the codes of
// the cells in the bricks they cannot step over (bricks of 4^3 cells): compositing the
// clear cells of visible bricks, isosurfaces the cells wholly on one side of the iso
// value. The codes are made when a classification serves a second frame: they take a
// pass over the taps of those bricks (on two cores, for a 256^3 / 512^3 volume, the 64^2
// frames after a new transfer function: 9.4-9.6 / 72-74 ms tri-linear, 24 / 202 ms
// tri-cubic; after a new iso value: 5.3-5.4 / 31-32 ms and 13 / 79 ms), which a single
// frame, or a transfer function or iso value being edited, would not win back.
bool wants_cell_codes(const Frame& frame) {
    if (frame.grid->brick_size() != MinMaxGrid::kFineBrick) return false;
    switch (frame.scene.mode) {
        case RenderMode::Composite:
            return true;
        case RenderMode::Isosurface:
            // Nearest reconstruction costs no more than reading a cell's code (0.97-0.98x
            // with them).
            return frame.scene.sampling.interpolation != Interpolation::Nearest;
        default:
            return false;
    }
}

// The cell codes of BrickClassification for classification `c` of `frame`.
void add_cell_codes(const Frame& frame, const Volume& volume, BrickClassification& c) {
    if (c.mode == RenderMode::Composite) {
        c.cells = visible_cells(volume, *frame.grid, c.visible, [&](ValueRange r) {
            return any_visible(frame.lut.entries(r), c.visible_before);
        });
        return;
    }
    LargeArray<std::uint8_t> spanned(c.iso_side.size());
    for (std::size_t b = 0; b < spanned.size(); ++b) spanned[b] = c.iso_side[b] == 0;
    c.cells = cell_codes<2>(volume, *frame.grid, spanned, [iso = c.iso](ValueRange r) {
        if (r.max < iso) return BrickClassification::kIsoBelow;
        return r.min > iso ? 0u : BrickClassification::kIsoSpanned;
    });
}

// The classification of the frame's bricks: where `cacheable` (the frame's grid is one of
// `data`'s), the one `data` keeps if it was made for the same key, else a new one, which
// `data` then keeps.
std::shared_ptr<const BrickClassification> classification(const Frame& frame,
                                                          const VolumeData& data,
                                                          bool cacheable) {
    BrickClassification key = classification_key(frame);
    if (cacheable) {
        std::shared_ptr<const BrickClassification> kept = data.kept_classification();
        if (kept && kept->made_for(key)) {
            if (!wants_cell_codes(frame) || !kept->cells.empty()) return kept;
            auto refined = std::make_shared<BrickClassification>(*kept);
            add_cell_codes(frame, data.volume(), *refined);
            data.keep_classification(refined);
            return refined;
        }
    }
    auto made = std::make_shared<BrickClassification>(std::move(key));
    classify_bricks(frame, *made);
    if (cacheable) data.keep_classification(made);
    return made;
}

// Compositing and isosurfaces leap over clear cubes of bricks by their distance fields:
// small bricks bound the matter tighter (4^3 cells made their frames 1.10-1.22x faster
// than 8^3). MIP tests its bricks every few samples against bounds that change along
// the ray: with 4^3 cells it took 6-15% fewer samples but no less time tri-linearly
// (0.92-1.05x; with the bricks bounded by the cells' Bernstein coefficients 0.99x /
// 1.00x for the CT head / 256^3 comparison views), for eight times the bricks to
// classify. A tri-cubic sample costs enough more that the samples spared pay: 1.08x /
// 1.04x (Zen 5, alternating processes, 5 rounds).
int brick_size_for(const Scene& scene) {
    if (scene.mode != RenderMode::Mip) return MinMaxGrid::kFineBrick;
    return scene.sampling.interpolation == Interpolation::Cubic
               ? MinMaxGrid::kFineBrick
               : MinMaxGrid::kCoarseBrick;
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
    const bool cubic = scene.sampling.interpolation == Interpolation::Cubic;
    frame.grid = options.empty_space_skipping
                     ? data.min_max_grid(cubic ? FilterTaps::Cubic : FilterTaps::Corners,
                                         brick_size_for(scene), scene.sampling.cubic_a)
                     : std::make_shared<const MinMaxGrid>(MinMaxGrid::unbounded());
    frame.bricks = classification(frame, data, options.empty_space_skipping);
    frame.packet_offsets_fit = packet_offsets_fit(volume.dims());
    frame.voxels = Grid(volume.dims());

    // render_tiles() writes every pixel.
    Image image(scene.image.width, scene.image.height, options.depth, Image::Unwritten{});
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
