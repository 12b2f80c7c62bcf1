// Writing OME-Zarr stores (see ome_zarr.h for what is written).
#include <fcntl.h>
#include <stdio.h>  // renameat2

#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "volvis/io/ome_zarr.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/thread_pool.h"

namespace volvis::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kChunkSize = 64;

// A folder beside the store being written, which becomes the store by one rename once
// every file is in it, and is removed with what it holds otherwise.
class TemporaryFolder {
  public:
    explicit TemporaryFolder(const fs::path& target) {
        fs::path parent = target.parent_path();
        std::string name = ((parent.empty() ? fs::path(".") : parent) /
                            str_cat(".", target.filename().string(), ".tmp-XXXXXX"))
                               .string();
        if (!::mkdtemp(name.data()))
            throw Error(target.string(), str_cat("cannot create a folder beside it: ",
                                                 std::strerror(errno)));
        path_ = name;
    }
    ~TemporaryFolder() {
        std::error_code ec;
        if (!path_.empty()) fs::remove_all(path_, ec);
    }
    TemporaryFolder(const TemporaryFolder&) = delete;
    TemporaryFolder& operator=(const TemporaryFolder&) = delete;

    const fs::path& path() const { return path_; }

    // RENAME_NOREPLACE: a folder that appeared at `target` meanwhile is never replaced
    // (a plain rename would replace an empty one).
    void rename_to(const fs::path& target) {
        if (::renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, target.c_str(),
                        RENAME_NOREPLACE) != 0)
            throw Error(target.string(), errno == EEXIST
                                             ? "appeared while the store was written; "
                                               "nothing was written"
                                             : str_cat("cannot rename the store into "
                                                       "place: ",
                                                       std::strerror(errno)));
        path_.clear();
    }

  private:
    fs::path path_;
};

void write_file(const fs::path& path, std::span<const std::byte> bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out) throw Error(path.string(), str_cat("write failed: ", std::strerror(errno)));
}

void write_json(const fs::path& path, const json& value, int indent) {
    std::string text = value.dump(indent) + "\n";
    write_file(path, std::as_bytes(std::span(text)));
}

std::string_view dtype_of(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return "|u1";
        case VoxelType::UInt16:
            return "<u2";
        case VoxelType::Int16:
            return "<i2";
        case VoxelType::Float32:
            break;
    }
    return "<f4";
}

struct ChunkRange {
    bool any = false;  // false for a float chunk without a finite voxel
    double min = 0, max = 0;
};

// Copies the chunk at `origin` of `volume` into `chunk` (kChunkSize^3 voxels, zero where
// it overhangs the volume: the fill value) and returns the range of its voxels inside.
template <typename T>
ChunkRange gather_chunk(const Volume& volume, Vec3i origin, T* chunk) {
    const Vec3i d = volume.dims();
    const int nx = std::min(kChunkSize, d.x - origin.x);
    const int ny = std::min(kChunkSize, d.y - origin.y);
    const int nz = std::min(kChunkSize, d.z - origin.z);
    std::fill_n(chunk, std::size_t(kChunkSize) * kChunkSize * kChunkSize, T(0));
    ChunkRange range;
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y) {
            const T* row =
                volume.data<T>() + volume.index(origin.x, origin.y + y, origin.z + z);
            T* to = chunk + (std::size_t(z) * kChunkSize + y) * kChunkSize;
            std::copy(row, row + nx, to);
            for (int x = 0; x < nx; ++x) {
                double v = double(row[x]);
                if (!std::isfinite(v)) continue;
                if (!range.any || v < range.min) range.min = v;
                if (!range.any || v > range.max) range.max = v;
                range.any = true;
            }
        }
    return range;
}

// Writes the chunks of one level into `folder` and returns its .zattrs (the ranges).
json write_chunks(const Volume& level, const fs::path& folder, const ZarrCodec& codec) {
    const Vec3i d = level.dims();
    const Vec3i counts{(d.x - 1) / kChunkSize + 1, (d.y - 1) / kChunkSize + 1,
                       (d.z - 1) / kChunkSize + 1};
    for (int cz = 0; cz < counts.z; ++cz)
        for (int cy = 0; cy < counts.y; ++cy)
            fs::create_directories(folder / std::to_string(cz) / std::to_string(cy));

    const int chunks = counts.x * counts.y * counts.z;
    std::vector<ChunkRange> ranges(static_cast<std::size_t>(chunks));
    std::mutex failure_mutex;
    std::exception_ptr failure;
    const std::size_t voxel_bytes = voxel_size(level.type());
    parallel_ranges(chunks, [&](int begin, int end) {
        try {
            std::vector<std::byte> chunk(std::size_t(kChunkSize) * kChunkSize *
                                         kChunkSize * voxel_bytes);
            for (int i = begin; i < end; ++i) {
                Vec3i c{i % counts.x, (i / counts.x) % counts.y,
                        i / (counts.x * counts.y)};
                ranges[std::size_t(i)] = visit_voxel_type(level.type(), [&](auto t) {
                    return gather_chunk(level, c * kChunkSize,
                                        reinterpret_cast<decltype(t)*>(chunk.data()));
                });
                to_native_order(chunk, level.type(), ByteOrder::Little);  // to little
                write_file(folder / std::to_string(c.z) / std::to_string(c.y) /
                               std::to_string(c.x),
                           encode_zarr_chunk(chunk, codec, voxel_bytes));
            }
        } catch (...) {
            std::lock_guard lock(failure_mutex);
            if (!failure) failure = std::current_exception();
        }
    });
    if (failure) std::rethrow_exception(failure);

    json minima = json::array(), maxima = json::array();
    bool integers = level.type() != VoxelType::Float32;
    for (const ChunkRange& r : ranges) {
        if (!r.any) {
            minima.push_back(nullptr);
            maxima.push_back(nullptr);
        } else if (integers) {
            minima.push_back(std::int64_t(r.min));
            maxima.push_back(std::int64_t(r.max));
        } else {
            minima.push_back(float(r.min));
            maxima.push_back(float(r.max));
        }
    }
    return {{"volvis", {{"chunk_min", minima}, {"chunk_max", maxima}}}};
}

void write_level(const Volume& level, const fs::path& folder, const ZarrCodec& codec) {
    fs::create_directory(folder);
    const Vec3i d = level.dims();
    json zarray = {{"zarr_format", 2},
                   {"shape", {d.z, d.y, d.x}},
                   {"chunks", {kChunkSize, kChunkSize, kChunkSize}},
                   {"dtype", dtype_of(level.type())},
                   {"compressor", to_json(codec)},
                   {"fill_value", 0},
                   {"order", "C"},
                   {"filters", nullptr},
                   {"dimension_separator", "/"}};
    write_json(folder / ".zarray", zarray, 4);
    // Compact: the ranges are two numbers per chunk.
    write_json(folder / ".zattrs", write_chunks(level, folder, codec), -1);
}

// `origin`: the position of voxel (0, 0, 0) of level 0, for a volume whose axes are the
// space's x, y and z (OME-Zarr has translations, no rotations).
json multiscales(Vec3f spacing, int levels, std::optional<Vec3d> origin) {
    json datasets = json::array();
    for (int k = 0; k < levels; ++k) {
        float factor = std::ldexp(1.f, k);
        json transformations = json::array();
        transformations.push_back(
            {{"type", "scale"},
             {"scale", {spacing.z * factor, spacing.y * factor, spacing.x * factor}}});
        if (origin) {
            // A voxel of level k is the mean of 2^k voxels along each axis: its centre
            // lies (2^k - 1) / 2 voxels of level 0 on from theirs.
            Vec3d shift = Vec3d(spacing) * (0.5 * (double(factor) - 1.0));
            Vec3d at = *origin + shift;
            transformations.push_back(
                {{"type", "translation"}, {"translation", {at.z, at.y, at.x}}});
        }
        datasets.push_back({{"path", std::to_string(k)},
                            {"coordinateTransformations", transformations}});
    }
    json axes = json::array();
    for (const char* name : {"z", "y", "x"})
        axes.push_back({{"name", name}, {"type", "space"}});
    return {{"multiscales",
             {{{"version", "0.4"},
               {"axes", axes},
               {"datasets", datasets},
               {"type", "mean"},
               {"metadata",
                {{"description",
                  "each level the mean of 2x2x2 voxels of the one before, "
                  "rounded for integer types"}}}}}}};
}

}  // namespace

ZarrCodec zarr_codec_named(std::string_view name, const std::string& path) {
    ZarrCodec codec;
    if (name == "none") return codec;
    if (name == "zlib") {
        codec.kind = ZarrCodec::Kind::Zlib;
        codec.level = 6;  // write_deflated's Z_DEFAULT_COMPRESSION
        return codec;
    }
    if (name == "blosc" || name.empty()) {
        codec.kind = ZarrCodec::Kind::Blosc;  // lz4, clevel 5, byte shuffle
        return codec;
    }
    throw Error(path, str_cat("unknown compression '", name,
                              "' (known: ", kZarrCompressions, ")"));
}

FileList ome_zarr_output_files(const std::string& path, const WriteOptions&) {
    return {path};
}

void write_ome_zarr(const Volume& volume, const std::string& path,
                    const WriteOptions& options) {
    if (is_standard_output(path))
        throw Error("-",
                    "an OME-Zarr store is a folder; it cannot go to standard output");
    ZarrCodec codec = zarr_codec_named(options.compression, path);
    fs::path target = fs::path(path).lexically_normal();
    if (!target.has_filename()) target = target.parent_path();
    std::error_code ec;
    if (fs::exists(fs::symlink_status(target, ec)))
        throw Error(path,
                    "already exists; nothing was written (an OME-Zarr store is "
                    "written only where nothing is)");

    TemporaryFolder folder(target);
    write_json(folder.path() / ".zgroup", json{{"zarr_format", 2}}, 4);
    write_level(volume, folder.path() / "0", codec);
    int levels = 1;
    // Each level is an eighth of the one before; the first stays the caller's.
    Volume coarser;
    const Volume* level = &volume;
    while (level->dims().x > kChunkSize || level->dims().y > kChunkSize ||
           level->dims().z > kChunkSize) {
        coarser = downsample_2x(*level);
        level = &coarser;
        write_level(*level, folder.path() / std::to_string(levels), codec);
        ++levels;
    }
    std::optional<Vec3d> origin;
    if (volume.orientation() && axis_aligned(*volume.orientation()))
        origin = volume.orientation()->origin;
    write_json(folder.path() / ".zattrs", multiscales(volume.spacing(), levels, origin),
               4);
    folder.rename_to(target);
}

}  // namespace volvis::io
