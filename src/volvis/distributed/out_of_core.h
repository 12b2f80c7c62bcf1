// A volume larger than the memory it may use, rendered part by part in one process. The
// volume is split into parts (the bricks of a k-d split, each with the ghost voxels its
// scenes need) small enough that several fit in the memory budget; a frame reads the
// parts it needs from the file by offsets (io::raw_source()) into a cache that holds at
// most the budget, dropping the least recently used part first.
//
// The parts are rendered one after another in the view's visibility order. Compositing
// continues each ray from the image of the parts in front (RenderOptions::in_front) and
// the other modes combine the parts' images as sort-last rendering does (compositing.h),
// so that the image is the one the whole volume in memory gives, bit for bit. Each part's
// value range comes from the source (a Zarr store's chunk ranges) or is measured once,
// when the volume is opened; a part that the frame's
// transfer function or isovalue leaves empty, or whose pixels the parts in front have
// all made opaque, is never read.
#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <optional>
#include <vector>

#include "volvis/distributed/brick_source.h"
#include "volvis/distributed/kd_split.h"
#include "volvis/render/renderer.h"

namespace volvis::distributed {

// What a frame of an OutOfCoreVolume did.
struct OutOfCoreStats {
    int parts = 0;     // in the volume's split
    int rendered = 0;  // parts the frame rendered
    int empty = 0;     // parts it skipped as empty for its scene
    int occluded = 0;  // parts it skipped behind opaque pixels
    int loaded = 0;    // parts it read from the file (not in the cache)
    std::uint64_t bytes_read = 0;
    std::uint64_t samples = 0;
    double milliseconds = 0.0;
};

class OutOfCoreVolume {
  public:
    // Opens the volume of `source`, to be rendered within `budget` bytes with scenes that
    // need at most `ghost` ghost voxels (ghost_voxels()): splits it into parts, and where
    // the source knows no range for them reads each once to measure it (keeping in the
    // cache what fits). Throws Error, naming the file, for a budget too small for any
    // split and as the source's reads do.
    OutOfCoreVolume(std::unique_ptr<const BrickSource> source, std::uint64_t budget,
                    int ghost);
    ~OutOfCoreVolume();

    Vec3i dims() const { return dims_; }
    Vec3f spacing() const { return spacing_; }
    ValueRange range() const { return range_; }  // the whole volume's finite values
    const std::optional<Orientation>& orientation() const { return orientation_; }
    int part_count() const { return split_->count(); }
    // The bytes the cache holds now: the parts' voxels and what their accelerators built.
    std::uint64_t cached_bytes() const { return cached_bytes_; }
    // Empties the cache, so that the next frame reads every part it renders (what a
    // benchmark of cold frames needs; the parts' ranges stay known).
    void drop_cached_parts();

    // `scene` resolved for the whole volume, as resolve_scene() would for it.
    Scene resolve(const Scene& scene) const;

    // Renders `scene` (resolved, see resolve()) with `options` (threads, early
    // termination...): the whole volume's image. Throws Error for a scene that needs more
    // ghost voxels than the volume was opened with.
    Image render(const Scene& scene, const RenderOptions& options = {},
                 OutOfCoreStats* stats = nullptr);

  private:
    struct CachedPart {
        int index = -1;
        std::unique_ptr<FrameCache> frames;
        std::uint64_t bytes = 0;
    };

    // Part i, from the cache or read from the file (dropping the least recently used
    // parts until it fits); `loaded` tells which.
    FrameCache& part(int i, const Scene& scene, bool& loaded, std::uint64_t& bytes_read);
    Volume read_part(int i, std::uint64_t& bytes_read) const;
    // Keeps `part` as the most recently used one.
    FrameCache& keep_part(CachedPart part);
    // Drops the least recently used parts, but the `keep` most recent ones, until
    // `incoming` more bytes fit in the budget.
    void fit_within_budget(std::uint64_t incoming, std::size_t keep);
    // The whole volume's largest gradient magnitude, measured on the first scene that
    // needs it (every part read once).
    float max_gradient(const Scene& scene);
    // Whether part i can show anything in frames of `scene` (by its value range).
    bool can_show(int i, const Scene& scene) const;

    std::unique_ptr<const BrickSource> source_;
    std::uint64_t budget_;
    int ghost_;
    Vec3i dims_;
    Vec3f spacing_;
    std::optional<Orientation> orientation_;
    ValueRange range_;
    std::unique_ptr<KdSplit> split_;
    std::vector<ValueRange> part_ranges_;  // of each part's voxels, its ghosts included
    std::list<CachedPart> cache_;          // most recently used first
    std::uint64_t cached_bytes_ = 0;
    std::optional<float> max_gradient_;
};

}  // namespace volvis::distributed
