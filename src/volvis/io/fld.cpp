#include "volvis/io/fld.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include "volvis/io/header_text.h"
#include "volvis/io/raw.h"
#include "volvis/io/raw_source.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::string_view kEndOfHeader = "\f\f";

struct FldHeader {
    std::int64_t dims[3] = {0, 0, 0};
    VoxelType type = VoxelType::UInt8;
    Vec3f spacing{1.f, 1.f, 1.f};
    std::uint64_t bytes = 0;  // header size including the two form feeds
};

// The header text before the two form feeds.
std::string header_before_form_feeds(const std::string& path, std::uint64_t file_size) {
    if (file_size == 0) throw Error(path, "empty file");
    std::string text = read_header_text(path, file_size);
    std::size_t end = text.find(kEndOfHeader);
    if (end == std::string::npos)
        throw Error(path,
                    str_cat("not an AVS field file: no end of header (two form feeds) "
                            "in the first ",
                            text.size(), " bytes"));
    text.resize(end);
    return text;
}

// Shortest text that reads back as exactly `value`: the extents must give the spacing
// back to the last bit.
std::string exact_double_text(double value) {
    char text[32];
    return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

// Data in a separate file is announced by "variable N file=NAME ..." lines.
void refuse_external_data(const KeyValues& values, const std::string& path) {
    for (const auto& [key, value] : values)
        if (key.starts_with("variable"))
            throw Error(
                path, str_cat("external data (", quoted_excerpt(str_cat(key, "=", value)),
                              ") is not supported"));
}

const std::string& required(const KeyValues& values, const std::string& path,
                            std::string_view key) {
    return required_value(values, path, key, '=');
}

std::int64_t integer(const KeyValues& values, const std::string& path,
                     std::string_view key) {
    return parse_integers(path, key, required(values, path, key), 1)[0];
}

// Throws unless `key` is absent (when optional) or has the one supported value.
void expect_value(const KeyValues& values, const std::string& path, std::string_view key,
                  std::string_view supported, bool optional) {
    if (optional && !values.contains(key)) return;
    const std::string& value = required(values, path, key);
    if (lowercase(value) != supported)
        throw Error(path, str_cat(key, "=", quoted_excerpt(value),
                                  " is not supported (only ", key, "=", supported, ")"));
}

VoxelType data_type(const KeyValues& values, const std::string& path) {
    std::string data = lowercase(required(values, path, "data"));
    if (data == "byte") return VoxelType::UInt8;
    if (data == "short") return VoxelType::Int16;
    if (data == "float") return VoxelType::Float32;
    throw Error(path, str_cat("data=", quoted_excerpt(data),
                              " is not supported (known: byte, short, float)"));
}

Vec3f spacing_from_extents(const KeyValues& values, const std::string& path,
                           const std::int64_t (&dims)[3]) {
    bool has_min = values.contains("min_ext"), has_max = values.contains("max_ext");
    if (!has_min && !has_max) return {1.f, 1.f, 1.f};
    std::vector<double> lo =
        parse_numbers(path, "min_ext", required(values, path, "min_ext"), 3);
    std::vector<double> hi =
        parse_numbers(path, "max_ext", required(values, path, "max_ext"), 3);
    Vec3f spacing{1.f, 1.f, 1.f};
    for (int a = 0; a < 3; ++a) {
        if (dims[a] <= 1) continue;
        auto s = float((hi[a] - lo[a]) / double(dims[a] - 1));
        if (!std::isfinite(s) || s <= 0.f)
            throw Error(path, str_cat("min_ext and max_ext give axis ", a + 1,
                                      " the spacing ", s, "; it must be positive"));
        spacing[a] = s;
    }
    return spacing;
}

FldHeader parse_header(const std::string& path, std::uint64_t file_size) {
    std::string text = header_before_form_feeds(path, file_size);
    KeyValues values = parse_key_values(text, '=');
    refuse_external_data(values, path);
    expect_value(values, path, "ndim", "3", false);
    expect_value(values, path, "nspace", "3", true);
    expect_value(values, path, "veclen", "1", true);
    expect_value(values, path, "field", "uniform", true);
    FldHeader header;
    for (int a = 0; a < 3; ++a)
        header.dims[a] = integer(values, path, str_cat("dim", a + 1));
    header.type = data_type(values, path);
    header.spacing = spacing_from_extents(values, path, header.dims);
    header.bytes = text.size() + kEndOfHeader.size();
    return header;
}

std::uint16_t max_value(const Volume& volume) {
    const std::uint16_t* v = volume.data<std::uint16_t>();
    return volume.empty() ? 0 : *std::max_element(v, v + volume.voxel_count());
}

// The AVS name of the type the voxels are written as.
std::string_view data_name(const Volume& volume, const std::string& path) {
    switch (volume.type()) {
        case VoxelType::UInt8:
            return "byte";
        case VoxelType::Int16:
            return "short";
        case VoxelType::Float32:
            return "float";
        case VoxelType::UInt16:
            break;
    }
    // uint16 values up to 32767 have the same bytes as int16 ones.
    std::uint16_t max = max_value(volume);
    if (max > 32767)
        throw Error(path,
                    str_cat("AVS fields have no unsigned 16-bit type and the value ", max,
                            " does not fit data=short; write .raw or .nrrd instead"));
    return "short";
}

std::string header_text(const Volume& volume, std::string_view data) {
    Vec3i d = volume.dims();
    Vec3f s = volume.spacing();
    auto extent = [&](int a) { return exact_double_text(double(s[a]) * (d[a] - 1)); };
    return str_cat("# AVS field file\n", "ndim=3\n", "dim1=", d.x, "\n", "dim2=", d.y,
                   "\n", "dim3=", d.z, "\n", "nspace=3\n", "veclen=1\n", "data=", data,
                   "\n", "field=uniform\n", "min_ext=0 0 0\n", "max_ext=", extent(0), " ",
                   extent(1), " ", extent(2), "\n", kEndOfHeader);
}

}  // namespace

bool sniff_fld(std::span<const std::byte> head, std::uint64_t /*file_size*/) {
    std::string_view text = as_text(head);
    return text.starts_with("# AVS") || has_key_line(text, "ndim", '=');
}

std::optional<RawSource> locate_fld(const std::string& path, const ReadOptions&) {
    std::uint64_t size = file_size(path);
    FldHeader header = parse_header(path, size);
    expect_voxel_bytes(path, size, header.bytes, header.dims[0], header.dims[1],
                       header.dims[2], header.type);
    const Vec3i dims{int(header.dims[0]), int(header.dims[1]), int(header.dims[2])};
    return RawSource{
        {path}, {dims, header.type, ByteOrder::Little, header.bytes, header.spacing}};
}

Volume read_fld(const std::string& path, const ReadOptions& options, FileList* files) {
    note_read(files, path);
    std::uint64_t size = file_size(path);
    FldHeader header = parse_header(path, size);
    expect_voxel_bytes(path, size, header.bytes, header.dims[0], header.dims[1],
                       header.dims[2], header.type);
    Volume volume = allocate_volume(path, header.dims[0], header.dims[1], header.dims[2],
                                    header.type, options);
    volume.set_spacing(header.spacing);
    std::ifstream in(path, std::ios::binary);
    in.seekg(std::streamoff(header.bytes));
    read_voxels(in, path, volume, ByteOrder::Little);
    return volume;
}

void write_fld(const Volume& volume, const std::string& path,
               const WriteOptions& options) {
    if (options.gzip) throw Error(path, "AVS field files cannot be compressed (--gzip)");
    std::string header = header_text(volume, data_name(volume, path));
    AtomicFile file(path);
    file.stream() << header;
    write_voxels(file.stream(), volume, ByteOrder::Little);
    file.commit();
}

FileList fld_output_files(const std::string& path, const WriteOptions&) { return {path}; }

}  // namespace volvis::io
