#include "volvis/io/raw.h"

#include <filesystem>
#include <fstream>

#include "volvis/io/voreen_dat.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

std::filesystem::path sidecar_path(const std::string& raw_path) {
    return std::filesystem::path(raw_path).replace_extension(".dat");
}

[[noreturn]] void throw_missing_layout(const std::string& path) {
    std::string hint;
    std::filesystem::path sidecar = sidecar_path(path);
    std::error_code ec;
    if (std::filesystem::exists(sidecar, ec))
        hint = str_cat(", or read ", sidecar.string());
    throw Error(path,
                str_cat("raw data has no header: give its layout with --raw-dims and "
                        "--raw-type",
                        hint));
}

}  // namespace

void expect_voxel_bytes(const std::string& path, std::uint64_t file_size,
                        std::uint64_t header_bytes, std::int64_t dx, std::int64_t dy,
                        std::int64_t dz, VoxelType type) {
    expect_voxel_bytes(path, file_size, header_bytes, dx, dy, dz, stored_type_of(type));
}

void expect_voxel_bytes(const std::string& path, std::uint64_t file_size,
                        std::uint64_t header_bytes, std::int64_t dx, std::int64_t dy,
                        std::int64_t dz, StoredType type) {
    std::uint64_t voxel_bytes = stored_volume_bytes(path, dx, dy, dz, type);
    if (file_size < header_bytes)
        throw Error(path, str_cat("truncated: ", file_size, " bytes, shorter than the ",
                                  header_bytes, "-byte header"));
    std::uint64_t data_bytes = file_size - header_bytes;
    if (data_bytes == voxel_bytes) return;
    throw Error(path, str_cat(data_bytes < voxel_bytes ? "truncated: " : "", dx, "x", dy,
                              "x", dz, " ", to_string(type), " voxels need ", voxel_bytes,
                              " bytes after the ", header_bytes,
                              "-byte header, the file has ", data_bytes));
}

Volume read_raw(const std::string& path, const ReadOptions& options, FileList* files) {
    if (!options.raw) throw_missing_layout(path);
    note_read(files, path);
    const RawLayout& layout = *options.raw;
    Vec3i d = layout.dims;
    const StoredType stored = layout.stored.value_or(stored_type_of(layout.type));
    expect_voxel_bytes(path, file_size(path), layout.header_bytes, d.x, d.y, d.z, stored);
    Volume volume = allocate_volume(path, d.x, d.y, d.z, layout.type, options);
    volume.set_spacing(layout.spacing);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    in.seekg(std::streamoff(layout.header_bytes));
    read_stored_voxels(in, path, volume, stored, layout.byte_order);
    return volume;
}

void write_raw(const Volume& volume, const std::string& path,
               const WriteOptions& options) {
    if (options.gzip) throw Error(path, "raw files cannot be compressed (--gzip)");
    write_voreen_pair(volume, sidecar_path(path).string(), path);
}

FileList raw_output_files(const std::string& path, const WriteOptions&) {
    return {path, sidecar_path(path).string()};
}

}  // namespace volvis::io
