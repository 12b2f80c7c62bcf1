#include "volvis/distributed/brick_reader.h"

#include <cstring>
#include <fstream>

#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::distributed {

std::vector<ReadRun> brick_runs(const io::RawSource& source, const VoxelBox& box) {
    const io::RawLayout& layout = source.layout;
    const std::uint64_t size = voxel_size(layout.type);
    const Vec3i d = layout.dims;
    const std::uint64_t row = std::uint64_t(box.dims().x) * size;
    const bool per_slice = source.files.size() > 1;
    std::vector<ReadRun> runs;
    std::uint64_t to = 0;
    for (int z = box.lo.z; z <= box.hi.z; ++z)
        for (int y = box.lo.y; y <= box.hi.y; ++y, to += row) {
            const std::size_t file = per_slice ? std::size_t(z) : 0;
            const std::uint64_t voxel =
                std::uint64_t(box.lo.x) +
                std::uint64_t(d.x) *
                    (std::uint64_t(y) +
                     std::uint64_t(d.y) * std::uint64_t(per_slice ? 0 : z));
            const std::uint64_t offset = layout.header_bytes + voxel * size;
            if (!runs.empty() && runs.back().file == file &&
                runs.back().offset + runs.back().bytes == offset)
                runs.back().bytes += row;
            else
                runs.push_back({file, offset, row, to});
        }
    return runs;
}

namespace {

// Runs of one file less than this apart are read with one call, through a staging
// buffer: a box narrower than the volume's rows reads a row per run, and a call per
// row costs more than copying the bytes between the rows.
constexpr std::uint64_t kMaxGap = std::uint64_t(64) << 10;
// The most one call through the staging buffer reads.
constexpr std::uint64_t kMaxSpan = std::uint64_t(16) << 20;

}  // namespace

Volume read_brick(const io::RawSource& source, const VoxelBox& box,
                  const io::ReadOptions& options) {
    const Vec3i d = box.dims();
    const std::string& name = source.files.front();
    Volume volume = io::allocate_volume(name, d.x, d.y, d.z, source.layout.type, options);
    volume.set_spacing(source.layout.spacing);
    std::byte* voxels = volume.bytes().data();
    const std::vector<ReadRun> runs = brick_runs(source, box);
    std::vector<std::byte> staging;
    std::ifstream in;
    std::size_t open = SIZE_MAX;
    for (std::size_t first = 0, last = 0; first < runs.size(); first = last) {
        // Runs first .. last - 1, read as the span of the file from `begin` to `end`.
        const ReadRun& run = runs[first];
        const std::uint64_t begin = run.offset;
        std::uint64_t end = begin + run.bytes;
        for (last = first + 1; last < runs.size(); ++last) {
            const ReadRun& next = runs[last];
            if (next.file != run.file || next.offset < end ||
                next.offset - end > kMaxGap ||
                next.offset + next.bytes - begin > kMaxSpan)
                break;
            end = next.offset + next.bytes;
        }
        const std::string& path = source.files[run.file];
        if (run.file != open) {
            in.close();
            in.clear();
            in.open(path, std::ios::binary);
            if (!in) throw Error(path, "cannot open");
            open = run.file;
        }
        const bool alone = last == first + 1;
        if (!alone) staging.resize(end - begin);
        char* into = reinterpret_cast<char*>(alone ? voxels + run.to : staging.data());
        in.seekg(std::streamoff(begin));
        in.read(into, std::streamsize(end - begin));
        if (std::uint64_t(in.gcount()) != end - begin)
            throw Error(path, str_cat("truncated: the brick's ", end - begin,
                                      " bytes at offset ", begin, " run past its end"));
        if (!alone)
            for (std::size_t i = first; i < last; ++i)
                std::memcpy(voxels + runs[i].to,
                            staging.data() + (runs[i].offset - begin), runs[i].bytes);
    }
    io::to_native_order(volume.bytes(), volume.type(), source.layout.byte_order);
    volume.update_range();
    return volume;
}

}  // namespace volvis::distributed
