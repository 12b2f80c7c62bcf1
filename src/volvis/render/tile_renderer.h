// The tile loop every integrator runs in: the image in 64 x 64 pixel tiles, dealt out to
// the threads from the centre out, each tile traced in stacks of packets (or ray by ray
// where the integrator or the volume has no packets).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <concepts>
#include <numeric>
#include <utility>
#include <vector>

#include "volvis/render/frame.h"
#include "volvis/render/image.h"
#include "volvis/render/packet.h"
#include "volvis/sample/filters.h"
#include "volvis/util/thread_pool.h"
#include "volvis/volume/volume.h"

namespace volvis {

// 64x64 pixel tiles: neighbouring rays share the cache lines of their bricks.
inline constexpr int kTileSize = 64;

// Whether an integrator has a packet form: trace_packets<kStack>(packets, x0, y0, x1,
// row_state, out, stats), a stack of packets at once, with uses_packets() telling
// whether a frame traces them.
template <typename Integrator>
concept TracesPackets = requires(const Integrator& in, const Packet* p, const int* y,
                                 typename Integrator::RowState* row, Pixel* const* out,
                                 RenderStats& stats) {
    in.template trace_packets<kStack>(p, 0, y, 0, row, out, stats);
    { in.uses_packets() } -> std::convertible_to<bool>;
};

// Traces blocks of pixels with an Integrator, which provides
//   std::optional<Segment> segment(px, py, stats)   the pixel's ray through the box
//   Pixel trace(segment, px, py, stats)             one ray
//   Pixel start_pixel(px, py)                       a ray's start (RenderOptions::in_front)
//   RowState                                        what a packet leaves the next in
//                                                   its row of a tile
// and, where it has them, packets (TracesPackets).
template <typename Integrator>
class BlockTracer {
  public:
    using RowState = typename Integrator::RowState;

    explicit BlockTracer(const Integrator& integrator) : in_(integrator) {}

    // Traces the pixels [x0, x1) x [y0, y1), at most kBlockX x kStack kBlockY of them,
    // into `image`: as one packet of rays in lock-step per kBlockY rows, all kStack at
    // once, where the integrator has packets for this frame, else ray by ray. A stack
    // of fewer rows holds empty packets below them, so that every stack is traced by
    // the same code. A packet counts the samples it evaluates in its open lanes, also
    // those that a single ray would step over because another lane's brick kept the
    // packet sampling. left[i] holds what the block to the left left for packet i (a
    // tile's stacks go row by row, left to right).
    void trace_stack(int x0, int y0, int x1, int y1, Image& image, RenderStats& stats,
                     RowState left[]) const {
        if constexpr (TracesPackets<Integrator>) {
            if (in_.uses_packets()) {
                Pixel pixels[kStack][simd::kLanes];
                int ys[kStack];
                Pixel* outs[kStack];
                for (int i = 0; i < kStack; ++i) {
                    ys[i] = y0 + i * kBlockY;
                    outs[i] = pixels[i];
                }
                const std::array<Packet, kStack> p = packets(
                    x0, ys, x1, y1, stats, std::make_integer_sequence<int, kStack>{});
                in_.template trace_packets<kStack>(p.data(), x0, ys, x1, left, outs,
                                                   stats);
                for (int i = 0; i < kStack; ++i)
                    store(pixels[i], x0, ys[i], x1, std::min(ys[i] + kBlockY, y1), image);
                return;
            }
        }
        static_assert(simd::kLanes == kBlockX * kBlockY);
        for (int y = y0; y < y1; y += kBlockY) {
            const int y_end = std::min(y + kBlockY, y1);
            Pixel pixels[simd::kLanes];
            for (int py = y; py < y_end; ++py)
                for (int px = x0; px < x1; ++px) {
                    Pixel& pixel = pixels[(py - y) * kBlockX + (px - x0)];
                    const std::optional<Segment> s = in_.segment(px, py, stats);
                    pixel = s ? in_.trace(*s, px, py, stats) : in_.start_pixel(px, py);
                }
            store(pixels, x0, y, x1, y_end, image);
        }
    }

  private:
    // The packets of the blocks in rows ys[i] .. ys[i] + kBlockY below y1 (empty where
    // ys[i] >= y1), each made where the array holds it: assigned to an array's
    // elements, each would be copied.
    template <int... I>
    std::array<Packet, sizeof...(I)> packets(int x0, const int* ys, int x1, int y1,
                                             RenderStats& stats,
                                             std::integer_sequence<int, I...>) const {
        return {in_.packet(x0, ys[I], x1, std::min(ys[I] + kBlockY, y1), stats)...};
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

    const Integrator& in_;
};

template <typename Integrator>
void render_tiles(const Integrator& integrator, Image& image,
                  const RenderOptions& options, RenderStats& total) {
    const BlockTracer<Integrator> tracer(integrator);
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
        // Counted on the worker's own stack: the per-thread results would share a cache
        // line.
        RenderStats stats;
        typename Integrator::RowState left[kStack];
        for (int next; (next = next_tile++) < tile_count;) {
            const int tile = order[std::size_t(next)];
            if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
                stats.cancelled = true;
                break;
            }
            int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
            int x1 = std::min(x0 + kTileSize, image.width());
            int y1 = std::min(y0 + kTileSize, image.height());
            constexpr int kRows = kStack * kBlockY;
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

// Renders the frame with Integrator<Filter>, Filter the frame's reconstruction filter for
// the volume's voxel type, with 32- or 64-bit lane offsets as the volume needs.
template <template <typename> class Integrator, simd::LaneOffsets Offsets, typename T>
void render_with_filter(const Frame& frame, const T* voxels, Vec3i dims, Image& image,
                        const RenderOptions& options, RenderStats& stats) {
    switch (frame.scene.sampling.interpolation) {
        case Interpolation::Nearest:
            return render_tiles(Integrator<NearestFilter<T, Offsets>>(
                                    frame, NearestFilter<T, Offsets>(voxels, dims)),
                                image, options, stats);
        case Interpolation::Linear:
            return render_tiles(
                Integrator<LinearFilter<T, Offsets>>(
                    frame, LinearFilter<T, Offsets>(voxels, dims, frame.voxel_pairs)),
                image, options, stats);
        case Interpolation::Cubic:
            return render_tiles(
                Integrator<CubicFilter<T, Offsets>>(
                    frame,
                    CubicFilter<T, Offsets>(voxels, dims, frame.scene.sampling.cubic_a)),
                image, options, stats);
    }
}

template <template <typename> class Integrator>
void render_with_filter(const Frame& frame, const Volume& volume, Image& image,
                        const RenderOptions& options, RenderStats& stats) {
    visit_voxel_type(volume.type(), [&](auto tag) {
        using T = decltype(tag);
        if (frame.packet_offsets_fit)
            render_with_filter<Integrator, simd::Int>(
                frame, volume.data<T>(), volume.dims(), image, options, stats);
        else
            render_with_filter<Integrator, simd::Long>(
                frame, volume.data<T>(), volume.dims(), image, options, stats);
    });
}

}  // namespace volvis
