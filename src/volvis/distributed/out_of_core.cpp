#include "volvis/distributed/out_of_core.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "volvis/distributed/brick_reader.h"
#include "volvis/distributed/compositing.h"
#include "volvis/distributed/part.h"
#include "volvis/render/lookup_tables.h"
#include "volvis/render/min_max_grid.h"
#include "volvis/scene/resolve_scene.h"
#include "volvis/util/error.h"
#include "volvis/util/large_arrays.h"

namespace volvis::distributed {

namespace {

// The parts are at most this fraction of the budget, so that the cache holds several and
// a frame turning around the volume finds most of the parts it needs.
constexpr std::uint64_t kPartsPerBudget = 4;

// The shares of the budget (one in kReuseShare, one in kWorkShare) left to freed arrays
// kept for reuse (large_arrays.h) and to what rendering a part builds beside its voxels
// and gradients (min/max grids, classifications, images); the parts have the rest.
constexpr std::uint64_t kReuseShare = 16, kWorkShare = 8;

// What a part costs per voxel: its voxels (the gradients are computed from them, see
// GradientField).
std::uint64_t bytes_per_voxel(VoxelType type) { return voxel_size(type); }

std::uint64_t voxel_count(const VoxelBox& box) {
    const Vec3i d = box.dims();
    return std::uint64_t(d.x) * std::uint64_t(d.y) * std::uint64_t(d.z);
}

// What a cached part holds: its voxels and its accelerator's gradients (it makes no
// voxel pairs).
std::uint64_t held_bytes(FrameCache& part) {
    return part.volume().bytes().size() + part.accelerator().gradient_bytes();
}

// The fewest parts whose largest, with its ghosts, costs at most `part_budget`.
std::unique_ptr<KdSplit> split_for(Vec3i dims, VoxelType type, int ghost,
                                   std::uint64_t part_budget, const std::string& path) {
    const std::uint64_t per_voxel = bytes_per_voxel(type);
    const std::uint64_t total =
        std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z) * per_voxel;
    int count =
        int(std::max<std::uint64_t>(1, total / std::max<std::uint64_t>(part_budget, 1)));
    for (;; ++count) {
        std::unique_ptr<KdSplit> split;
        try {
            split = std::make_unique<KdSplit>(dims, count);
        } catch (const Error&) {
            throw Error(path,
                        str_cat("a memory budget of ", part_budget * kPartsPerBudget,
                                " bytes is too small to render this volume in parts"));
        }
        std::uint64_t largest = 0;
        for (int i = 0; i < count; ++i)
            largest = std::max(largest, voxel_count(split->with_ghosts(i, ghost)));
        if (largest * per_voxel <= part_budget) return split;
    }
}

// The values a reconstruction inside a part whose voxels span `r` can take: tri-cubic
// samples overshoot, by at most 1.2 times the span (the magnitudes of its weights sum to
// at most 3.4), and every filter rounds.
ValueRange reconstructed_range(ValueRange r, Interpolation interpolation,
                               ValueRange whole) {
    const float margin = rounding_margin(whole);
    if (interpolation == Interpolation::Cubic)
        return widened(r, 1.2f * (r.max - r.min) + margin);
    return widened(r, margin);
}

// Whether every pixel that brick `box` can cover has reached the opacity at which rays
// stop: a conservative test on the box's projected corners.
bool behind_opaque_pixels(const VoxelBox& box, Vec3f spacing, const Camera& camera,
                          const Image& image, float threshold) {
    if (!(threshold <= 1.f)) return false;  // no early termination
    float x0 = std::numeric_limits<float>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3i c{corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y,
                      corner & 4 ? box.hi.z : box.lo.z};
        const std::optional<ImagePoint> p = camera.image_position(Vec3f(c) * spacing);
        if (!p) return false;
        x0 = std::min(x0, p->x), x1 = std::max(x1, p->x);
        y0 = std::min(y0, p->y), y1 = std::max(y1, p->y);
    }
    // A pixel a ray through the box can reach, with a pixel of margin for rounding.
    const int px0 = std::max(0, int(std::floor(x0)) - 1),
              px1 = std::min(image.width() - 1, int(std::ceil(x1)) + 1);
    const int py0 = std::max(0, int(std::floor(y0)) - 1),
              py1 = std::min(image.height() - 1, int(std::ceil(y1)) + 1);
    for (int y = py0; y <= py1; ++y)
        for (int x = px0; x <= px1; ++x)
            if (image.at(x, y).a < threshold) return false;
    return true;
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                     start)
        .count();
}

}  // namespace

OutOfCoreVolume::OutOfCoreVolume(std::unique_ptr<const BrickSource> source,
                                 std::uint64_t budget, int ghost)
    : source_(std::move(source)), budget_(budget), ghost_(ghost) {
    dims_ = source_->dims();
    spacing_ = source_->spacing();
    orientation_ = source_->orientation();
    // Freed arrays that the process keeps for reuse count against the budget.
    const std::uint64_t reuse = budget_ / kReuseShare;
    limit_large_array_cache(reuse);
    budget_ -= reuse + budget_ / kWorkShare;
    split_ = split_for(dims_, source_->type(), ghost_, budget_ / kPartsPerBudget,
                       source_->path());
    // Every part's range, and with them the whole volume's. Parts read to measure it stay
    // in the cache while they fit, but those of float volumes, which are read again once
    // the whole range is known, as their non-finite voxels take it (make_part_finite()).
    const bool keep = source_->type() != VoxelType::Float32;
    ValueRange combined{std::numeric_limits<float>::infinity(),
                        -std::numeric_limits<float>::infinity()};
    std::uint64_t bytes_read = 0;
    for (int i = 0; i < split_->count(); ++i) {
        std::optional<ValueRange> r = source_->range(split_->with_ghosts(i, ghost_));
        std::optional<Volume> part;
        if (!r) {
            part = read_part(i, bytes_read);
            r = finite_range(*part);
        }
        part_ranges_.push_back(*r);
        combined = {std::min(combined.min, r->min), std::max(combined.max, r->max)};
        if (!part || !keep) continue;
        const std::uint64_t bytes = part->bytes().size();
        if (cached_bytes_ + bytes > budget_) continue;
        keep_part({i,
                   std::make_unique<FrameCache>(
                       std::make_shared<const Volume>(std::move(*part)),
                       VoxelPairsPolicy::Never),
                   bytes});
    }
    range_ = whole_range(combined);
}

OutOfCoreVolume::~OutOfCoreVolume() = default;

Volume OutOfCoreVolume::read_part(int i, std::uint64_t& bytes_read) const {
    Volume part = source_->read(split_->with_ghosts(i, ghost_));
    bytes_read += part.bytes().size();
    return part;
}

Scene OutOfCoreVolume::resolve(const Scene& scene) const {
    return resolve_scene(scene, dims_, spacing_, range_, orientation_);
}

FrameCache& OutOfCoreVolume::keep_part(CachedPart part) {
    cache_.push_front(std::move(part));
    cached_bytes_ += cache_.front().bytes;
    return *cache_.front().frames;
}

void OutOfCoreVolume::drop_cached_parts() {
    cache_.clear();
    cached_bytes_ = 0;
}

void OutOfCoreVolume::fit_within_budget(std::uint64_t incoming, std::size_t keep) {
    while (cache_.size() > keep && cached_bytes_ + incoming > budget_) {
        cached_bytes_ -= cache_.back().bytes;
        cache_.pop_back();
    }
}

FrameCache& OutOfCoreVolume::part(int i, const Scene& scene, bool& loaded,
                                  std::uint64_t& bytes_read) {
    auto cached = std::find_if(cache_.begin(), cache_.end(),
                               [i](const CachedPart& p) { return p.index == i; });
    loaded = cached == cache_.end();
    if (loaded) {
        // Room for its voxels before they are read.
        fit_within_budget(voxel_count(split_->with_ghosts(i, ghost_)) *
                              bytes_per_voxel(source_->type()),
                          0);
        Volume part = read_part(i, bytes_read);
        make_part_finite(part, range_);
        const std::uint64_t bytes = part.bytes().size();
        keep_part(
            {i,
             std::make_unique<FrameCache>(std::make_shared<const Volume>(std::move(part)),
                                          VoxelPairsPolicy::Never),
             bytes});
    } else {
        cache_.splice(cache_.begin(), cache_, cached);
    }
    // What the scene's frames build (gradients) counts against the budget too.
    CachedPart& front = cache_.front();
    front.frames->accelerator().prepare(scene);
    const std::uint64_t bytes = held_bytes(*front.frames);
    cached_bytes_ += bytes - front.bytes;
    front.bytes = bytes;
    fit_within_budget(0, 1);
    return *front.frames;
}

float OutOfCoreVolume::max_gradient(const Scene& scene) {
    if (max_gradient_) return *max_gradient_;
    float largest = 0.f;
    bool loaded = false;
    std::uint64_t bytes_read = 0;
    for (int i = 0; i < split_->count(); ++i) {
        FrameCache& p = part(i, scene, loaded, bytes_read);
        largest = std::max(
            largest, brick_max_gradient(*p.accelerator().gradients(), split_->brick(i),
                                        split_->with_ghosts(i, ghost_).lo));
    }
    max_gradient_ = largest;
    return largest;
}

bool OutOfCoreVolume::can_show(int i, const Scene& scene) const {
    const ValueRange r = part_ranges_[std::size_t(i)];
    if (!(r.min <= r.max)) return false;  // no finite voxel: every one is made finite
    const ValueRange values =
        reconstructed_range(r, scene.sampling.interpolation, range_);
    switch (scene.mode) {
        case RenderMode::Composite: {
            const LookupTable1D lut(scene.transfer_function, range_.min, range_.max,
                                    scene.sampling.step);
            const EntrySpan span = lut.entries(values);
            for (int e = span.first; e <= span.last; ++e)
                if (lut.entry(e).a > 0.f) return true;
            return false;
        }
        case RenderMode::Isosurface:
            return values.min <= *scene.iso.value && *scene.iso.value <= values.max;
        default:
            return true;
    }
}

Image OutOfCoreVolume::render(const Scene& scene, const RenderOptions& options,
                              OutOfCoreStats* stats_out) {
    const auto start = std::chrono::steady_clock::now();
    if (ghost_voxels(scene) > ghost_)
        throw Error("render",
                    "the scene needs more ghost voxels between the parts of the "
                    "volume than it was opened with");
    OutOfCoreStats stats;
    stats.parts = split_->count();
    const int width = scene.image.width, height = scene.image.height;
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    const Camera camera(scene.view, Vec3f(dims_ - Vec3i(1, 1, 1)) * spacing_, width,
                        height);
    const VisibilityOrder order(camera, spacing_);
    const CompositeOp op = composite_op(scene.mode);
    const float gradient = mode_uses_gradients(scene) ? max_gradient(scene) : 0.f;

    Image image(width, height);    // Over: the parts in front, composited
    std::vector<float> fragments;  // the other operators: the parts' images combined
    for (int i : order.front_to_back(*split_)) {
        if (!can_show(i, scene)) {
            ++stats.empty;
            continue;
        }
        if (op == CompositeOp::Over &&
            behind_opaque_pixels(split_->brick(i), spacing_, camera, image,
                                 scene.sampling.early_termination)) {
            ++stats.occluded;
            continue;
        }
        bool loaded = false;
        FrameCache& p = part(i, scene, loaded, stats.bytes_read);
        stats.loaded += loaded;
        ++stats.rendered;
        RenderOptions o =
            part_options(options, scene.mode, split_->brick(i),
                         split_->with_ghosts(i, ghost_), dims_, range_, gradient);
        RenderStats part_stats;
        if (op == CompositeOp::Over) {
            o.in_front = &image;
            image = p.render(scene, o, &part_stats);
        } else {
            std::vector<float> f = to_fragments(p.render(scene, o, &part_stats), op);
            if (fragments.empty())
                fragments = std::move(f);
            else
                combine(op, fragments.data(), f.data(), fragments.data(), pixels);
        }
        stats.samples += part_stats.samples;
    }
    if (op != CompositeOp::Over && !fragments.empty()) {
        image = from_fragments(fragments, width, height, op);
        if (op == CompositeOp::Maximum) color_mip_values(image, scene, range_);
    }
    stats.milliseconds = milliseconds_since(start);
    if (stats_out) *stats_out = stats;
    return image;
}

}  // namespace volvis::distributed
