#include "volvis/io/tuwien_dat.h"

#include <array>
#include <fstream>

#include "volvis/io/header_text.h"
#include "volvis/io/raw.h"
#include "volvis/io/raw_source.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::uint64_t kHeaderBytes = 6;

std::array<std::int64_t, 3> header_dims(std::span<const std::byte> header) {
    auto le16 = [&](int i) {
        return std::int64_t(std::to_integer<unsigned>(header[2 * i]) |
                            std::to_integer<unsigned>(header[2 * i + 1]) << 8);
    };
    return {le16(0), le16(1), le16(2)};
}

std::array<std::int64_t, 3> read_header_dims(const std::string& path,
                                             std::uint64_t size) {
    if (size == 0) throw Error(path, "empty file");
    std::array<std::byte, kHeaderBytes> header{};
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    in.read(reinterpret_cast<char*>(header.data()), std::streamsize(header.size()));
    // A .dat that is neither kind most often is a Voreen header with a mistake in it.
    if (looks_like_text(std::span(header).first(std::size_t(in.gcount()))))
        throw Error(path,
                    "not a volume: neither a Voreen .dat header (no 'ObjectFileName:' "
                    "line) nor a binary TU Wien .dat");
    if (size < kHeaderBytes)
        throw Error(
            path, str_cat("truncated: ", size, " bytes, shorter than the 6-byte header"));
    return header_dims(header);
}

}  // namespace

bool sniff_tuwien_dat(std::span<const std::byte> head, std::uint64_t file_size) {
    if (head.size() < kHeaderBytes) return false;
    std::array<std::int64_t, 3> d = header_dims(head);
    // Each dimension is below 2^16, so the product cannot overflow.
    return d[0] > 0 && d[1] > 0 && d[2] > 0 &&
           kHeaderBytes + 2 * std::uint64_t(d[0] * d[1] * d[2]) == file_size;
}

Volume read_tuwien_dat(const std::string& path, const ReadOptions& options,
                       FileList* files) {
    note_read(files, path);
    std::uint64_t size = file_size(path);
    auto [dx, dy, dz] = read_header_dims(path, size);
    expect_voxel_bytes(path, size, kHeaderBytes, dx, dy, dz, VoxelType::UInt16);
    Volume volume = allocate_volume(path, dx, dy, dz, VoxelType::UInt16, options);
    std::ifstream in(path, std::ios::binary);
    in.seekg(std::streamoff(kHeaderBytes));
    read_voxels(in, path, volume, ByteOrder::Little);
    return volume;
}

std::optional<RawSource> locate_tuwien_dat(const std::string& path, const ReadOptions&) {
    std::uint64_t size = file_size(path);
    auto [dx, dy, dz] = read_header_dims(path, size);
    expect_voxel_bytes(path, size, kHeaderBytes, dx, dy, dz, VoxelType::UInt16);
    RawLayout layout;
    layout.dims = {int(dx), int(dy), int(dz)};
    layout.type = VoxelType::UInt16;
    layout.header_bytes = kHeaderBytes;
    return RawSource{{path}, layout};
}

}  // namespace volvis::io
