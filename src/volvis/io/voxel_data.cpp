#include "volvis/io/voxel_data.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <istream>
#include <ostream>
#include <vector>

#include "volvis/util/error.h"
#include "volvis/util/progress.h"

namespace volvis::io {

namespace {

constexpr ByteOrder kNativeOrder =
    std::endian::native == std::endian::little ? ByteOrder::Little : ByteOrder::Big;

}  // namespace

bool writes_format(const std::string& path, const WriteOptions& options,
                   std::string_view extension) {
    if (!options.format.empty()) return options.format == extension;
    std::string name = path;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return name.ends_with(extension);
}

std::vector<std::filesystem::path> regular_files_in(const std::string& folder,
                                                    std::error_code& ec) {
    namespace fs = std::filesystem;
    std::vector<fs::path> files;
    ec.clear();
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code status;
        if (it->is_regular_file(status)) files.push_back(it->path());
    }
    return files;
}

std::vector<std::filesystem::path> regular_files_in(const std::string& folder) {
    std::error_code ec;
    std::vector<std::filesystem::path> files = regular_files_in(folder, ec);
    if (ec) throw Error(folder, str_cat("cannot list the folder: ", ec.message()));
    return files;
}

std::uint64_t file_size(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw Error(path, "no such file");
    if (std::filesystem::is_directory(path, ec))
        throw Error(path, "is a folder, not a file");
    auto size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(path, str_cat("cannot read: ", ec.message()));
    return size;
}

void check_memory_budget(const std::string& path, std::uint64_t bytes,
                         const ReadOptions& options) {
    if (bytes > options.max_memory)
        throw Error(path, str_cat("volume needs ", bytes,
                                  " bytes, more than the memory budget of ",
                                  options.max_memory, " (see --max-memory)"));
}

Volume allocate_volume(const std::string& path, std::int64_t dx, std::int64_t dy,
                       std::int64_t dz, VoxelType type, const ReadOptions& options) {
    std::uint64_t bytes = checked_volume_bytes(path, dx, dy, dz, type);
    check_memory_budget(path, bytes, options);
    if (dx > INT32_MAX || dy > INT32_MAX || dz > INT32_MAX)
        throw Error(path, str_cat("dimension ", std::max({dx, dy, dz}), " is too large"));
    return Volume({int(dx), int(dy), int(dz)}, type);
}

namespace {

// Swaps every value of type U (an unsigned integer of the value's size) in place: a
// byte-swap builtin per value, a loop the compiler can vectorize, where reversing the
// bytes of each value one by one is not.
template <typename U, typename Swap>
void swap_values(std::span<std::byte> values, Swap swap) {
    U value;
    for (std::size_t at = 0; at + sizeof(U) <= values.size(); at += sizeof(U)) {
        std::memcpy(&value, values.data() + at, sizeof(U));
        value = swap(value);
        std::memcpy(values.data() + at, &value, sizeof(U));
    }
}

}  // namespace

void to_native_order(std::span<std::byte> values, std::size_t value_size,
                     ByteOrder order) {
    if (order == kNativeOrder) return;
    switch (value_size) {
        case 2:
            return swap_values<std::uint16_t>(
                values, [](std::uint16_t v) { return __builtin_bswap16(v); });
        case 4:
            return swap_values<std::uint32_t>(
                values, [](std::uint32_t v) { return __builtin_bswap32(v); });
        case 8:
            return swap_values<std::uint64_t>(
                values, [](std::uint64_t v) { return __builtin_bswap64(v); });
        default:
            return;  // single bytes have no order
    }
}

void to_native_order(std::span<std::byte> voxels, VoxelType type, ByteOrder order) {
    to_native_order(voxels, voxel_size(type), order);
}

void finish_voxels(Volume& volume, ByteOrder order) {
    std::span<std::byte> bytes = volume.bytes();
    ValueRangeAccumulator range;
    for (std::size_t at = 0; at < bytes.size(); at += kVoxelChunkBytes) {
        std::span<std::byte> chunk =
            bytes.subspan(at, std::min(kVoxelChunkBytes, bytes.size() - at));
        to_native_order(chunk, volume.type(), order);
        range.add(chunk, volume.type());
    }
    volume.set_range(range);
}

std::uint64_t locate_voxel_data(const std::string& data_path, std::uint64_t available,
                                std::int64_t skip, std::uint64_t bytes) {
    std::uint64_t offset =
        skip == -1 ? available - std::min(available, bytes) : std::uint64_t(skip);
    std::uint64_t held = available - std::min(available, offset);
    if (held != bytes)
        throw Error(data_path,
                    str_cat(held < bytes ? "truncated: " : "", "header promises ", bytes,
                            " bytes of voxel data, the file holds ", held));
    return offset;
}

void read_voxels(std::istream& in, const std::string& path, Volume& volume,
                 ByteOrder order) {
    std::span<std::byte> bytes = volume.bytes();
    Progress progress("reading", bytes.size());
    ValueRangeAccumulator range;
    for (std::size_t at = 0; at < bytes.size();) {
        std::span<std::byte> chunk =
            bytes.subspan(at, std::min(kVoxelChunkBytes, bytes.size() - at));
        in.read(reinterpret_cast<char*>(chunk.data()), std::streamsize(chunk.size()));
        auto got = std::uint64_t(in.gcount());
        if (got != chunk.size())
            throw Error(path, str_cat("truncated: expected ", bytes.size(),
                                      " bytes of voxel data, found ", at + got));
        to_native_order(chunk, volume.type(), order);
        range.add(chunk, volume.type());
        progress.advance(chunk.size());
        at += chunk.size();
    }
    volume.set_range(range);
}

void write_voxels(std::ostream& out, const Volume& volume, ByteOrder order) {
    std::span<const std::byte> bytes = volume.bytes();
    Progress progress("writing", bytes.size());
    if (order == kNativeOrder || voxel_size(volume.type()) == 1) {
        for (std::size_t at = 0; at < bytes.size(); at += kVoxelChunkBytes) {
            std::size_t n = std::min(kVoxelChunkBytes, bytes.size() - at);
            out.write(reinterpret_cast<const char*>(bytes.data() + at),
                      std::streamsize(n));
            progress.advance(n);
        }
        return;
    }
    // Swap in chunks so that writing never doubles the memory a volume takes.
    std::vector<std::byte> chunk;
    for (std::size_t at = 0; at < bytes.size(); at += kVoxelChunkBytes) {
        std::size_t n = std::min(kVoxelChunkBytes, bytes.size() - at);
        chunk.assign(bytes.begin() + at, bytes.begin() + at + n);
        to_native_order(chunk, volume.type(), order);  // swapping is its own inverse
        out.write(reinterpret_cast<const char*>(chunk.data()), std::streamsize(n));
        progress.advance(n);
    }
}

}  // namespace volvis::io
