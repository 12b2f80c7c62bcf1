#include "volvis/io/voreen_dat.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "volvis/io/header_text.h"
#include "volvis/io/raw.h"
#include "volvis/io/raw_source.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

struct FormatName {
    std::string_view name;
    VoxelType type;
};
constexpr FormatName kFormats[] = {{"UCHAR", VoxelType::UInt8},
                                   {"USHORT", VoxelType::UInt16},
                                   {"SHORT", VoxelType::Int16},
                                   {"FLOAT", VoxelType::Float32}};

const std::string& required(const KeyValues& values, const std::string& path,
                            std::string_view key) {
    return required_value(values, path, key, ':');
}

VoxelType format_type(const KeyValues& values, const std::string& path) {
    const std::string& format = required(values, path, "Format");
    for (const FormatName& f : kFormats)
        if (lowercase(format) == lowercase(f.name)) return f.type;
    throw Error(path, str_cat("Format: ", quoted_excerpt(format),
                              " is not supported (known: UCHAR, USHORT, SHORT, FLOAT)"));
}

std::string_view format_name(VoxelType type) {
    for (const FormatName& f : kFormats)
        if (f.type == type) return f.name;
    return "FLOAT";
}

Vec3f slice_thickness(const KeyValues& values, const std::string& path) {
    if (!values.contains("slicethickness")) return {1.f, 1.f, 1.f};
    std::vector<double> t = parse_numbers(path, "SliceThickness",
                                          required(values, path, "SliceThickness"), 3);
    Vec3f spacing{float(t[0]), float(t[1]), float(t[2])};
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(spacing[a]) || spacing[a] <= 0.f)
            throw Error(path,
                        str_cat("SliceThickness ",
                                quoted_excerpt(required(values, path, "SliceThickness")),
                                " must be three positive numbers"));
    return spacing;
}

// ObjectFileName, resolved against the header's folder; throws if that file is missing or
// cannot be looked up (a name longer than the system allows, say).
std::string data_file(const KeyValues& values, const std::string& path) {
    const std::string& name = required(values, path, "ObjectFileName");
    std::string file = path_beside(path, name);
    std::error_code ec;
    bool found = std::filesystem::is_regular_file(file, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
        throw Error(path, str_cat("data file ", quoted_excerpt(name),
                                  " (ObjectFileName): ", ec.message()));
    if (!found)
        throw Error(path, str_cat("data file ", quoted_excerpt(name),
                                  " (ObjectFileName) not found at ", file));
    return file;
}

std::string raw_beside(const std::string& dat_path) {
    return std::filesystem::path(dat_path).replace_extension(".raw").string();
}

RawLayout data_layout(const KeyValues& values, const std::string& path) {
    std::string_view model = values.contains("objectmodel")
                                 ? required(values, path, "ObjectModel")
                                 : std::string_view("I");
    if (model != "I")
        throw Error(path, str_cat("ObjectModel: ", quoted_excerpt(model),
                                  " is not supported (only I, scalars)"));
    std::vector<std::int64_t> d =
        parse_integers(path, "Resolution", required(values, path, "Resolution"), 3);
    checked_volume_bytes(path, d[0], d[1], d[2],
                         VoxelType::UInt8);  // positive, no overflow
    for (std::int64_t n : d)
        if (n > INT32_MAX) throw Error(path, str_cat("Resolution ", n, " is too large"));
    RawLayout layout;
    layout.dims = {int(d[0]), int(d[1]), int(d[2])};
    layout.type = format_type(values, path);
    layout.spacing = slice_thickness(values, path);
    return layout;
}

std::string header_text(const Volume& volume, const std::string& raw_name) {
    Vec3i d = volume.dims();
    Vec3f s = volume.spacing();
    return str_cat("ObjectFileName: ", raw_name, "\n", "Resolution:     ", d.x, " ", d.y,
                   " ", d.z, "\n", "SliceThickness: ", exact_float_text(s.x), " ",
                   exact_float_text(s.y), " ", exact_float_text(s.z), "\n",
                   "Format:         ", format_name(volume.type()), "\n",
                   "ObjectModel:    I\n");
}

bool is_voreen_header(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(512, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    auto bytes = std::as_bytes(std::span(head));
    return sniff_voreen_dat(bytes, bytes.size());
}

}  // namespace

bool sniff_voreen_dat(std::span<const std::byte> head, std::uint64_t /*file_size*/) {
    return looks_like_text(head) && has_key_line(as_text(head), "ObjectFileName", ':');
}

Volume read_voreen_dat(const std::string& path, const ReadOptions& options,
                       FileList* files) {
    note_read(files, path);
    KeyValues values = parse_key_values(read_header_text(path, file_size(path)), ':');
    ReadOptions data_options = options;
    data_options.raw = data_layout(values, path);
    return read_raw(data_file(values, path), data_options, files);
}

std::optional<RawSource> locate_voreen_dat(const std::string& path,
                                           const ReadOptions& options) {
    KeyValues values = parse_key_values(read_header_text(path, file_size(path)), ':');
    ReadOptions data_options = options;
    data_options.raw = data_layout(values, path);
    return raw_source(data_file(values, path), data_options);
}

void write_voreen_dat(const Volume& volume, const std::string& path,
                      const WriteOptions& options) {
    if (options.gzip) throw Error(path, "Voreen volumes cannot be compressed (--gzip)");
    write_voreen_pair(volume, path, raw_beside(path));
}

FileList voreen_dat_output_files(const std::string& path, const WriteOptions&) {
    return {raw_beside(path), path};
}

void write_voreen_pair(const Volume& volume, const std::string& dat_path,
                       const std::string& raw_path) {
    std::error_code ec;
    if (std::filesystem::exists(dat_path, ec) && !is_voreen_header(dat_path))
        throw Error(raw_path,
                    str_cat("would replace ", dat_path,
                            ", which is not a Voreen header; choose another name"));
    std::string raw_name = std::filesystem::path(raw_path).filename().string();
    AtomicFile raw(raw_path), dat(dat_path);
    write_voxels(raw.stream(), volume, ByteOrder::Little);
    dat.stream() << header_text(volume, raw_name);
    raw.commit();
    try {
        dat.commit();
    } catch (const Error&) {
        // A data file without its header is useless; a device or FIFO written in place
        // stays.
        if (!raw.direct()) std::filesystem::remove(raw.target_path(), ec);
        throw;
    }
}

}  // namespace volvis::io
