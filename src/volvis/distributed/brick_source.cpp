#include "volvis/distributed/brick_source.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "volvis/distributed/brick_reader.h"
#include "volvis/io/voxel_data.h"

namespace volvis::distributed {

io::FileList RawBrickSource::files() const {
    io::FileList files = {path_};
    files.insert(files.end(), source_.files.begin(), source_.files.end());
    return files;
}

Volume RawBrickSource::read(const VoxelBox& box) const {
    return read_brick(source_, box, options_);
}

ZarrBrickSource::ZarrBrickSource(std::string path, const io::ReadOptions& options)
    : path_(std::move(path)),
      options_(options),
      store_(io::ZarrStore::open(path_, options_, &metadata_)) {}

namespace {

// The chunks of `level` that hold voxels of `box`: from `lo` to `hi` per axis.
void chunks_of(const io::ZarrLevel& level, const VoxelBox& box, Vec3i& lo, Vec3i& hi) {
    for (int a = 0; a < 3; ++a) {
        lo[a] = box.lo[a] / level.chunk_shape[a];
        hi[a] = box.hi[a] / level.chunk_shape[a];
    }
}

}  // namespace

Volume ZarrBrickSource::read(const VoxelBox& box) const {
    const io::ZarrLevel& l = level();
    const Vec3i d = box.dims();
    Volume volume = io::allocate_volume(path_, d.x, d.y, d.z, l.type, options_);
    volume.set_spacing(l.spacing);
    const std::size_t size = voxel_size(l.type);
    std::vector<std::byte> chunk(l.chunk_bytes());
    Vec3i lo, hi;
    chunks_of(l, box, lo, hi);
    for (int cz = lo.z; cz <= hi.z; ++cz)
        for (int cy = lo.y; cy <= hi.y; ++cy)
            for (int cx = lo.x; cx <= hi.x; ++cx) {
                store_.read_chunk(0, {cx, cy, cz}, chunk);
                // The voxels of the chunk inside the box, row by row.
                const Vec3i origin = Vec3i(cx, cy, cz) * l.chunk_shape;
                const Vec3i from = max(box.lo, origin);
                const Vec3i to = min(box.hi, origin + l.chunk_shape - Vec3i(1, 1, 1));
                const std::size_t row = std::size_t(to.x - from.x + 1) * size;
                for (int z = from.z; z <= to.z; ++z)
                    for (int y = from.y; y <= to.y; ++y) {
                        const std::size_t in = std::size_t(from.x - origin.x) +
                                               std::size_t(l.chunk_shape.x) *
                                                   (std::size_t(y - origin.y) +
                                                    std::size_t(l.chunk_shape.y) *
                                                        std::size_t(z - origin.z));
                        std::memcpy(volume.bytes().data() +
                                        volume.index(from.x - box.lo.x, y - box.lo.y,
                                                     z - box.lo.z) *
                                            size,
                                    chunk.data() + in * size, row);
                    }
            }
    volume.update_range();
    return volume;
}

std::optional<ValueRange> ZarrBrickSource::range(const VoxelBox& box) const {
    const io::ZarrLevel& l = level();
    if (l.chunk_ranges.empty()) return std::nullopt;
    ValueRange r{std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity()};
    Vec3i lo, hi;
    chunks_of(l, box, lo, hi);
    for (int cz = lo.z; cz <= hi.z; ++cz)
        for (int cy = lo.y; cy <= hi.y; ++cy)
            for (int cx = lo.x; cx <= hi.x; ++cx)
                if (const std::optional<ValueRange>& c =
                        l.chunk_ranges[l.chunk_number({cx, cy, cz})])
                    r = {std::min(r.min, c->min), std::max(r.max, c->max)};
    return r;
}

}  // namespace volvis::distributed
