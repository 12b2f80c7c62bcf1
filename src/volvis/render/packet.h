// Packets: kLanes rays traced in lock-step, one per lane of the SIMD vectors of
// util/simd.h, and the per-lane types the packet integrators share.
#pragma once

#include <array>
#include <bit>
#include <cstring>

#include "volvis/render/frame.h"
#include "volvis/util/force_inline.h"
#include "volvis/util/simd.h"

namespace volvis {

// A packet's pixels along x and y: 4 x 4 with sixteen lanes, 4 x 2 with eight.
inline constexpr int kBlockX = 4, kBlockY = simd::kLanes / kBlockX;
// The lane of the last pixel in the row of `lane`.
constexpr int last_in_row(int lane) { return lane | (kBlockX - 1); }

// MIP, compositing and isosurfaces trace the four packets of a block (4 x 4, 4 x 8 or
// 4 x 16 pixels with four, eight or sixteen lanes) in one loop, so that one packet's
// loads overlap the others' waits (the comparison views of bench/vtk_compare measure
// it: more than four gain nothing).
inline constexpr int kStack = 4;

// kLanes rays, lane i through pixel (x0 + i % 4, y0 + i / 4). Lane i takes the n[i]
// samples of its ray, t0[i] + j step for j < n[i] as on the ray's own Segment, at the
// packet's steps k = k0[i] + j; lanes outside the image or missing the volume have
// n = 0 (and a ray that stays at the origin). A lane starts at the step that puts its
// samples on the same planes t = const as the other lanes' (but for the jitter), not
// at its own first sample: the rays enter the volume at different depths, and taken
// from their entries on, a packet's tri-cubic samples at one step lie several cells
// apart; on common planes they lie within three cells of one another, and
// SharedFootprint reads their tri-cubic footprints at once. The brick tests look for a
// lane that starts later at its first sample (PacketTracer::sample_at()).
struct Packet {
    simd::Float ox, oy, oz;  // origin, the whole volume's index space
    simd::Float dx, dy, dz;  // direction, index space per world unit
    simd::Float t0, t_enter, t_exit;
    simd::Mask hit;  // the lanes whose ray meets the box within the cuts
    // The lanes whose t_enter and t_exit lie on outer faces (Segment::entry_face); none
    // of the lanes that miss.
    simd::Mask entry_face, exit_face;
    simd::Int k0, n;
    simd::Int k_end;       // k0 + n
    simd::Float k0_steps;  // k0 as a float
    int n_max = 0;         // the packet's steps: the largest k_end
    int last_start = 0;    // the largest k0
    // Samples per voxel along each axis (0 along an axis the lane does not advance on).
    simd::Float samples_x, samples_y, samples_z;
    simd::Vec3 to_eye;
    Vec3f offset{0.f, 0.f, 0.f};  // as Segment::offset
    bool offset_set = false;      // whether `offset` is other than zero (a part's)

    // Inlined everywhere (as the small members below): an out-of-line call in a packet
    // loop spills its vectors.
    VOLVIS_FORCE_INLINE void position(simd::Float t, simd::Float& x, simd::Float& y,
                                      simd::Float& z) const {
        x = ox + dx * t, y = oy + dy * t, z = oz + dz * t;
        // Subtracting zero would change no bit, but the three subtractions in every
        // position cost the packet loops several percent (MIP most).
        if (offset_set) x = x - offset.x, y = y - offset.y, z = z - offset.z;
    }
    // The lanes that take a sample at step k.
    VOLVIS_FORCE_INLINE simd::Mask takes(int k) const {
        return (k0 <= simd::splat(k)) & (simd::splat(k) < k_end);
    }
    // The lanes that start after step k.
    VOLVIS_FORCE_INLINE simd::Mask starts_after(int k) const {
        return simd::splat(k) < k0;
    }
    // The first step at which one of `lanes` starts, or n_max if none is set.
    VOLVIS_FORCE_INLINE int first_start(simd::Mask lanes) const {
        using namespace simd;
        return any(lanes) ? min_lane(select(lanes, k0, splat(n_max))) : n_max;
    }
    // The Segment of lane i, for the code that goes lane by lane.
    Segment segment(int i) const {
        return {{ox[i], oy[i], oz[i]},
                {dx[i], dy[i], dz[i]},
                {to_eye.x[i], to_eye.y[i], to_eye.z[i]},
                t_enter[i],
                t_exit[i],
                offset,
                entry_face[i] != 0,
                exit_face[i] != 0};
    }
};

// Where the lanes at (x, y, z) are in a cell grid (clamped to it, as in march()).
struct CellPosition {
    simd::Int x, y, z;
};
VOLVIS_FORCE_INLINE inline CellPosition cell_position(const CellGrid& grid, simd::Float x,
                                                      simd::Float y, simd::Float z) {
    auto along = [&grid](simd::Float c, int count) {
        return simd::to_int(simd::min(simd::max(c * (1.f / grid.size), simd::splat(0.f)),
                                      simd::splat(float(count - 1))));
    };
    return {along(x, grid.dims.x), along(y, grid.dims.y), along(z, grid.dims.z)};
}
VOLVIS_FORCE_INLINE inline simd::Int cell_index(const CellGrid& grid,
                                                const CellPosition& c) {
    return c.x + grid.dims.x * (c.y + grid.dims.y * c.z);
}

// Step k of every lane of a packet: its distance along the ray and position. A lane
// that starts later lies at its first sample, where the brick tests look for it (and
// one that has ended beyond its last).
struct PacketSample {
    simd::Float t, x, y, z;
};
// The brick of each lane of a sample.
struct PacketBrick {
    CellPosition cell;
    simd::Int index;
};

// Count packets in turns: step(packets[i], rays[i]) for each ray still busy, until none
// is; a step says whether its ray goes on.
template <int Count, typename Ray, typename Step>
VOLVIS_FORCE_INLINE inline void take_turns(const Packet* packets, Ray* rays,
                                           Step&& step) {
    for (bool any_busy = true; any_busy;) {
        any_busy = false;
        for (int i = 0; i < Count; ++i)
            if (rays[i].busy) any_busy |= (rays[i].busy = step(packets[i], rays[i]));
    }
}

// The composited samples of a packet that wait to be shaded. Where shading leaves
// opacity as it is, a sample's weight in its pixel, (1 - a) alpha, is known before
// its colour is shaded, so a packet can composite the opacities as it goes and
// queue the positions, colours and weights of the samples it takes; the queue
// shades them kLanes at a time, whichever lanes they come from: a packet's own
// samples would leave many of the gradient's lanes idle.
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

}  // namespace volvis
