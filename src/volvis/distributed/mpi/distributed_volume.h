// A volume rendered by every rank of MPI_COMM_WORLD, sort-last: each rank holds one
// brick of its k-d split (with the ghost voxels the scenes need), renders it as a part
// of the whole (RenderOptions::part), and the parts' images are composited by binary
// swap and gathered on rank 0 (compositing.h), as 8-bit pixels.
//
// Every member is collective: all ranks call it, in the same order. A failure on any
// rank (a file it cannot read, memory) makes every rank throw the same CollectiveError,
// with the first failing rank's message, before any image is made.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "volvis/distributed/compositing.h"
#include "volvis/distributed/kd_split.h"
#include "volvis/io/volume_io.h"
#include "volvis/render/renderer.h"

namespace volvis::distributed {

// What a distributed frame took.
struct FrameStats {
    int ranks = 1;
    // Per rank: preparing its part for the scene (gradients, min/max grid on a first
    // frame) and rendering it; the least and the most of the ranks.
    double render_ms_min = 0.0, render_ms_max = 0.0;
    // The same in CPU time (all the rank's threads): the work of a part, which on a
    // machine shared with other ranks or jobs the wall-clock time overstates.
    double render_cpu_ms_min = 0.0, render_cpu_ms_max = 0.0;
    // Binary swap and gathering, from the moment the slowest rank finished rendering.
    double composite_ms = 0.0;
    double frame_ms = 0.0;  // the whole frame on rank 0
    // Image bytes sent by all ranks together (the fold, the rounds, the gather), and by
    // the rank that sent most.
    std::uint64_t bytes_sent = 0, bytes_sent_max = 0;
    std::uint64_t samples = 0;  // by all ranks
};

class DistributedVolume {
  public:
    // Reads this rank's brick of the volume `path` with `ghost` ghost voxels (the largest
    // ghost_voxels() of the scenes to render). Where the format stores its voxels raw
    // (io::raw_source()), every rank reads its brick's bytes by offsets and nobody reads
    // the rest; otherwise rank 0 reads the volume whole and sends each rank its brick.
    DistributedVolume(const std::string& path, const io::ReadOptions& options, int ghost);
    ~DistributedVolume();

    Vec3i dims() const { return dims_; }
    Vec3f spacing() const { return spacing_; }
    ValueRange range() const { return range_; }  // the whole volume's finite values
    bool read_by_offsets() const { return by_offsets_; }
    const KdSplit& split() const { return *split_; }
    const Volume& part() const { return cache_->volume(); }
    // On rank 0, the files it read (or found the voxels in): those no output may
    // replace. Empty on the other ranks.
    const io::FileList& files_read() const { return files_read_; }

    // `scene` resolved for the whole volume, as resolve_scene() would for it.
    Scene resolve(const Scene& scene) const;

    // Renders `scene` (resolved, see resolve()) with the options (threads; the brick
    // and part are this rank's): on rank 0 the image's 8-bit RGBA pixels over the scene's
    // background, rows top to bottom, as Image::to_rgba8() gives them; nothing on the
    // other ranks. Each rank quantises the finished pixels it holds after binary swap
    // before rank 0 gathers them, so that the gather moves 4 bytes a pixel rather than
    // the 16 or 20 of the fragments. `in_turn` is for timing on a machine with fewer
    // cores than ranks: the ranks render one after another, each with the machine to
    // itself, as each would on its own node.
    std::vector<std::uint8_t> render_rgba8(const Scene& scene,
                                           const RenderOptions& options = {},
                                           FrameStats* stats = nullptr,
                                           bool in_turn = false);

  private:
    // What a frame leaves on a rank once binary swap is done: its finished pixels are
    // fragments_ over plan.result.
    struct Swapped {
        CompositePlan plan;
        CompositeOp op = CompositeOp::Over;
        std::chrono::steady_clock::time_point frame_start, composite_start;
        double render_ms = 0.0, render_cpu_ms = 0.0;
        std::uint64_t sent = 0, samples = 0;
    };
    Swapped render_and_swap(const Scene& scene, const RenderOptions& options,
                            bool in_turn);
    // The frame's statistics, once the gather is done (collective).
    void report(const Swapped& frame, FrameStats* stats) const;

    int rank_ = 0, size_ = 1, ghost_ = 0;
    Vec3i dims_{1, 1, 1};
    Vec3f spacing_{1.f, 1.f, 1.f};
    std::optional<Orientation> orientation_;  // as rank 0 read it
    ValueRange range_;
    io::FileList files_read_;
    bool by_offsets_ = false;
    std::unique_ptr<KdSplit> split_;
    VoxelBox box_;  // the part's voxels: the brick and its ghosts
    std::unique_ptr<FrameCache> cache_;
    std::optional<float> max_gradient_;  // the whole volume's, once a scene needed it
    // The fragment buffers, kept from frame to frame: taken afresh, their pages would be
    // faulted in every frame (the allocator returns such large blocks to the system).
    std::vector<float> fragments_, received_;
    Image piece_;  // this rank's finished pixels, to quantise
};

}  // namespace volvis::distributed
