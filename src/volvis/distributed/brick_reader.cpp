#include "volvis/distributed/brick_reader.h"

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

Volume read_brick(const io::RawSource& source, const VoxelBox& box,
                  const io::ReadOptions& options) {
    const Vec3i d = box.dims();
    const std::string& name = source.files.front();
    Volume volume = io::allocate_volume(name, d.x, d.y, d.z, source.layout.type, options);
    volume.set_spacing(source.layout.spacing);
    std::byte* voxels = volume.bytes().data();
    std::ifstream in;
    std::size_t open = SIZE_MAX;
    for (const ReadRun& run : brick_runs(source, box)) {
        const std::string& path = source.files[run.file];
        if (run.file != open) {
            in.close();
            in.clear();
            in.open(path, std::ios::binary);
            if (!in) throw Error(path, "cannot open");
            open = run.file;
        }
        in.seekg(std::streamoff(run.offset));
        in.read(reinterpret_cast<char*>(voxels + run.to), std::streamsize(run.bytes));
        if (std::uint64_t(in.gcount()) != run.bytes)
            throw Error(path,
                        str_cat("truncated: the brick's ", run.bytes, " bytes at offset ",
                                run.offset, " run past its end"));
    }
    io::to_native_order(volume.bytes(), volume.type(), source.layout.byte_order);
    volume.update_range();
    return volume;
}

}  // namespace volvis::distributed
