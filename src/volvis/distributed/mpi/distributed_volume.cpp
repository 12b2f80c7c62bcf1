#include "volvis/distributed/mpi/distributed_volume.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>

#include "volvis/distributed/brick_reader.h"
#include "volvis/distributed/compositing.h"
#include "volvis/distributed/mpi/mpi_session.h"
#include "volvis/distributed/part.h"
#include "volvis/io/raw_source.h"
#include "volvis/io/voxel_data.h"
#include "volvis/scene/resolve_scene.h"
#include "volvis/volume/finite_voxels.h"

namespace volvis::distributed {

namespace {

constexpr int kPartTag = 1, kFoldTag = 2, kSwapTag = 3;

// The CPU time of this process (all its threads): what its rendering costs whatever
// else the machine runs.
double cpu_milliseconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                     start)
        .count();
}

// Voxel bytes in messages of at most 1 GiB (MPI counts are ints).
constexpr std::uint64_t kChunk = std::uint64_t(1) << 30;

void send_bytes(std::span<const std::byte> bytes, int to) {
    for (std::uint64_t at = 0; at < bytes.size(); at += kChunk)
        MPI_Send(bytes.data() + at,
                 int(std::min<std::uint64_t>(kChunk, bytes.size() - at)), MPI_BYTE, to,
                 kPartTag, MPI_COMM_WORLD);
}

void receive_bytes(std::span<std::byte> bytes, int from) {
    for (std::uint64_t at = 0; at < bytes.size(); at += kChunk)
        MPI_Recv(bytes.data() + at,
                 int(std::min<std::uint64_t>(kChunk, bytes.size() - at)), MPI_BYTE, from,
                 kPartTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

// What rank 0 tells the others of the volume.
struct Description {
    int by_offsets = 0;
    int dims[3] = {1, 1, 1};
    int type = 0;
    float spacing[3] = {1.f, 1.f, 1.f};
    // The orientation, where has_orientation: the origin, then the axes one by one.
    int has_orientation = 0, patient = 0;
    double origin[3] = {0.0, 0.0, 0.0};
    double axes[3][3] = {};
};

Description describe(Vec3i dims, VoxelType type, Vec3f spacing,
                     const std::optional<Orientation>& orientation, bool by_offsets) {
    Description d;
    d.by_offsets = by_offsets;
    for (int a = 0; a < 3; ++a) d.dims[a] = dims[a], d.spacing[a] = spacing[a];
    d.type = int(type);
    if (orientation) {
        d.has_orientation = 1;
        d.patient = orientation->patient;
        for (int a = 0; a < 3; ++a) {
            d.origin[a] = orientation->origin[a];
            for (int b = 0; b < 3; ++b)
                d.axes[a][b] = orientation->axes[std::size_t(a)][b];
        }
    }
    return d;
}

std::optional<Orientation> orientation_of(const Description& d) {
    if (!d.has_orientation) return std::nullopt;
    Orientation o;
    o.patient = d.patient != 0;
    o.origin = {d.origin[0], d.origin[1], d.origin[2]};
    for (std::size_t a = 0; a < 3; ++a)
        o.axes[a] = {d.axes[a][0], d.axes[a][1], d.axes[a][2]};
    return o;
}

// The pixels of one fragment, as one MPI element, so that counts are pixels.
class PixelType {
  public:
    explicit PixelType(int floats) {
        MPI_Type_contiguous(floats, MPI_FLOAT, &type_);
        MPI_Type_commit(&type_);
    }
    ~PixelType() { MPI_Type_free(&type_); }
    PixelType(const PixelType&) = delete;
    PixelType& operator=(const PixelType&) = delete;
    MPI_Datatype get() const { return type_; }

  private:
    MPI_Datatype type_;
};

}  // namespace

DistributedVolume::DistributedVolume(const std::string& path,
                                     const io::ReadOptions& options, int ghost)
    : rank_(world_rank()), size_(world_size()), ghost_(ghost) {
    // Rank 0 finds out how the volume is stored, and reads it whole unless it can be
    // read by offsets.
    std::optional<io::RawSource> source;
    std::optional<Volume> whole;
    Description d;
    collectively([&] {
        if (rank_ != 0) return;
        source = io::raw_source(path, options);
        if (source) {
            files_read_ = {path};
            files_read_.insert(files_read_.end(), source->files.begin(),
                               source->files.end());
            const io::RawLayout& l = source->layout;
            d = describe(l.dims, l.type, l.spacing, source->orientation, true);
            return;
        }
        whole = io::read_volume(path, options, &files_read_);
        make_voxels_finite(*whole);
        d = describe(whole->dims(), whole->type(), whole->spacing(), whole->orientation(),
                     false);
    });
    MPI_Bcast(&d, int(sizeof d), MPI_BYTE, 0, MPI_COMM_WORLD);
    by_offsets_ = d.by_offsets != 0;
    dims_ = {d.dims[0], d.dims[1], d.dims[2]};
    spacing_ = {d.spacing[0], d.spacing[1], d.spacing[2]};
    orientation_ = orientation_of(d);
    const auto type = VoxelType(d.type);
    split_ = collectively([&] { return std::make_unique<KdSplit>(dims_, size_); });
    box_ = split_->with_ghosts(rank_, ghost_);

    std::optional<Volume> part;
    if (by_offsets_) {
        // Every rank reads its own brick, from the files as it sees them.
        part = collectively([&] {
            if (rank_ != 0) {
                source = io::raw_source(path, options);
                const io::RawLayout* l = source ? &source->layout : nullptr;
                if (!l || l->dims != dims_ || l->type != type)
                    throw Error(
                        path, str_cat("is not the volume rank 0 reads (", dims_.x, "x",
                                      dims_.y, "x", dims_.z, " ", to_string(type), ")"));
            }
            return read_brick(*source, box_, options);
        });
    } else {
        // Rank 0 cuts every rank's part from the whole volume and sends it.
        part = collectively([&] {
            if (rank_ == 0) return cut_part(*whole, box_);
            const Vec3i p = box_.dims();
            Volume v = io::allocate_volume(path, p.x, p.y, p.z, type, options);
            v.set_spacing(spacing_);
            return v;
        });
        if (rank_ == 0) {
            for (int r = 1; r < size_; ++r)
                send_bytes(cut_part(*whole, split_->with_ghosts(r, ghost_)).bytes(), r);
            whole.reset();
        } else {
            receive_bytes(part->bytes(), 0);
            part->update_range();
        }
    }

    // The whole volume's range from the parts' (ghost voxels are voxels of the whole).
    const ValueRange mine = finite_range(*part);
    float local[2] = {mine.min, -mine.max}, combined[2];
    MPI_Allreduce(local, combined, 2, MPI_FLOAT, MPI_MIN, MPI_COMM_WORLD);
    range_ = whole_range({combined[0], -combined[1]});
    make_part_finite(*part, range_);
    cache_ =
        std::make_unique<FrameCache>(std::make_shared<const Volume>(std::move(*part)));
}

DistributedVolume::~DistributedVolume() = default;

Scene DistributedVolume::resolve(const Scene& scene) const {
    return resolve_scene(scene, dims_, spacing_, range_, orientation_);
}

DistributedVolume::Swapped DistributedVolume::render_and_swap(const Scene& scene,
                                                              const RenderOptions& base,
                                                              bool in_turn) {
    Swapped f;
    f.frame_start = std::chrono::steady_clock::now();
    double prepare_ms = 0.0, prepare_cpu_ms = 0.0;
    collectively([&] {
        const auto start = std::chrono::steady_clock::now();
        const double cpu_start = cpu_milliseconds();
        cache_->accelerator().prepare(scene);
        prepare_ms = milliseconds_since(start);
        prepare_cpu_ms = cpu_milliseconds() - cpu_start;
    });
    if (mode_uses_gradients(scene) && !max_gradient_) {
        float mine = brick_max_gradient(*cache_->accelerator().gradients(),
                                        split_->brick(rank_), box_.lo),
              largest = 0.f;
        MPI_Allreduce(&mine, &largest, 1, MPI_FLOAT, MPI_MAX, MPI_COMM_WORLD);
        max_gradient_ = largest;
    }
    const RenderOptions options =
        part_options(base, scene.mode, split_->brick(rank_), box_, dims_, range_,
                     max_gradient_.value_or(0.f));
    const CompositeOp op = f.op = composite_op(scene.mode);
    RenderStats render_stats;
    std::vector<float>& fragments = fragments_;
    std::optional<std::string> failure;
    auto render_part = [&] {
        const auto start = std::chrono::steady_clock::now();
        const double cpu_start = cpu_milliseconds();
        try {
            to_fragments(cache_->render(scene, options, &render_stats), op, fragments);
        } catch (const std::exception& e) {
            failure = e.what();
        }
        f.render_ms = prepare_ms + milliseconds_since(start);
        f.render_cpu_ms = prepare_cpu_ms + cpu_milliseconds() - cpu_start;
    };
    if (!in_turn) render_part();
    for (int turn = 0; in_turn && turn < size_; ++turn) {
        barrier_asleep();
        if (turn == rank_) render_part();
    }
    agree(failure);  // and every rank has rendered
    f.samples = render_stats.samples;

    f.composite_start = std::chrono::steady_clock::now();
    const std::size_t pixels = std::size_t(scene.image.width) * scene.image.height;
    const std::size_t c = std::size_t(channels(op));
    const PixelType pixel{int(c)};
    const Vec3f extent = Vec3f(dims_ - Vec3i(1, 1, 1)) * spacing_;
    const VisibilityOrder order(
        Camera(scene.view, extent, scene.image.width, scene.image.height), spacing_);
    f.plan = composite_plan(*split_, order, rank_, pixels);
    const CompositePlan& plan = f.plan;
    if (plan.fold_to >= 0) {
        MPI_Send(fragments.data(), int(pixels), pixel.get(), plan.fold_to, kFoldTag,
                 MPI_COMM_WORLD);
        f.sent += pixels * c * sizeof(float);
    }
    std::vector<float>& received = received_;
    if (plan.fold_from >= 0) {
        received.resize(pixels * c);
        MPI_Recv(received.data(), int(pixels), pixel.get(), plan.fold_from, kFoldTag,
                 MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (plan.fold_front)
            combine(op, fragments.data(), received.data(), fragments.data(), pixels);
        else
            combine(op, received.data(), fragments.data(), fragments.data(), pixels);
    }
    for (const SwapRound& round : plan.rounds) {
        received.resize(round.keep.size() * c);
        MPI_Sendrecv(fragments.data() + round.give.begin * c, int(round.give.size()),
                     pixel.get(), round.partner, kSwapTag, received.data(),
                     int(round.keep.size()), pixel.get(), round.partner, kSwapTag,
                     MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        f.sent += round.give.size() * c * sizeof(float);
        float* kept = fragments.data() + round.keep.begin * c;
        if (round.front)
            combine(op, kept, received.data(), kept, round.keep.size());
        else
            combine(op, received.data(), kept, kept, round.keep.size());
    }
    return f;
}

void DistributedVolume::report(const Swapped& f, FrameStats* stats_out) const {
    const double composite_ms = milliseconds_since(f.composite_start);
    if (!stats_out) return;
    // Three reductions rather than one per figure: on a loaded machine each costs a wait
    // for the slowest rank to be scheduled.
    FrameStats& s = *stats_out;
    s.ranks = size_;
    double times[5] = {-f.render_ms, f.render_ms, composite_ms, -f.render_cpu_ms,
                       f.render_cpu_ms},
           largest[5];
    MPI_Allreduce(times, largest, 5, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    s.render_ms_min = -largest[0], s.render_ms_max = largest[1];
    s.composite_ms = largest[2];
    s.render_cpu_ms_min = -largest[3], s.render_cpu_ms_max = largest[4];
    std::uint64_t counts[2] = {f.sent, f.samples}, sums[2];
    MPI_Allreduce(counts, sums, 2, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    s.bytes_sent = sums[0], s.samples = sums[1];
    MPI_Allreduce(&f.sent, &s.bytes_sent_max, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
    s.frame_ms = milliseconds_since(f.frame_start);
}

std::vector<std::uint8_t> DistributedVolume::render_rgba8(const Scene& scene,
                                                          const RenderOptions& options,
                                                          FrameStats* stats,
                                                          bool in_turn) {
    Swapped f = render_and_swap(scene, options, in_turn);
    // Each rank makes its finished pixels what the image will hold, as rank 0 would.
    const PixelRange& mine = f.plan.result;
    const std::size_t c = std::size_t(channels(f.op));
    Image& piece = piece_;
    from_fragments(
        std::span<const float>(fragments_).subspan(mine.begin * c, mine.size() * c),
        int(mine.size()), 1, f.op, piece);
    if (f.op == CompositeOp::Maximum) color_mip_values(piece, scene, range_);
    const std::vector<std::uint8_t> bytes = piece.to_rgba8(scene.image.background);
    const std::size_t pixels = std::size_t(scene.image.width) * scene.image.height;
    std::vector<int> counts, offsets;
    std::vector<std::uint8_t> image;
    if (rank_ == 0) {
        for (const PixelRange& r : result_ranges(*split_, pixels)) {
            counts.push_back(int(4 * r.size()));
            offsets.push_back(int(4 * r.begin));
        }
        image.resize(4 * pixels);
    } else {
        f.sent += bytes.size();
    }
    MPI_Gatherv(bytes.data(), int(bytes.size()), MPI_BYTE, image.data(), counts.data(),
                offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
    report(f, stats);
    return image;
}

}  // namespace volvis::distributed
