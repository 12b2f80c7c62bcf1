#include "volvis/io/legacy_vtk.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>

#include "volvis/io/header_fields.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::string_view kMagic = "# vtk DataFile Version";

struct LegacyHeader {
    bool binary = false;
    std::optional<std::vector<std::int64_t>> dims;
    Vec3f spacing{1.f, 1.f, 1.f};
    StoredType type = StoredType::UInt8;
    // COLOR_SCALARS: bytes, written as text over 255 in ASCII files.
    bool color = false;
    std::uint64_t data_offset = 0;  // where the values start
};

struct TypeName {
    std::string_view name;
    StoredType type;
};

// The legacy names of the types read; the first of a type is the one written.
constexpr TypeName kTypeNames[] = {
    {"unsigned_char", StoredType::UInt8}, {"char", StoredType::Int8},
    {"short", StoredType::Int16},         {"unsigned_short", StoredType::UInt16},
    {"int", StoredType::Int32},           {"unsigned_int", StoredType::UInt32},
    {"vtktypeint64", StoredType::Int64},  {"vtktypeuint64", StoredType::UInt64},
    {"float", StoredType::Float32},       {"double", StoredType::Float64},
};

StoredType parse_type(const std::string& path, std::string_view name) {
    for (const TypeName& t : kTypeNames)
        if (t.name == name) return t.type;
    throw Error(path, str_cat("SCALARS type ", quoted_excerpt(name),
                              " is not read (types read: unsigned_char, char, short, "
                              "unsigned_short, int, unsigned_int, vtktypeint64, "
                              "vtktypeuint64, float, double)"));
}

std::string_view type_name(VoxelType type) {
    const StoredType stored = stored_type_of(type);
    for (const TypeName& t : kTypeNames)
        if (t.type == stored) return t.name;
    return "float";
}

Vec3f parse_spacing(const std::string& path, std::string_view keyword,
                    std::string_view values) {
    std::vector<double> s = double_values(path, keyword, values);
    if (s.size() != 3)
        throw Error(path,
                    str_cat(keyword, " ", quoted_excerpt(values), " must be 3 numbers"));
    for (double v : s)
        if (!std::isfinite(v) || v <= 0.0 || float(v) <= 0.f)
            throw Error(
                path, str_cat(keyword, " ", quoted_excerpt(values), " must be positive"));
    return {float(s[0]), float(s[1]), float(s[2])};
}

LegacyHeader parse_header(const std::string& path, std::uint64_t file_size) {
    std::string text = read_header_text(path, file_size);
    std::size_t at = 0;
    std::optional<std::string_view> magic = next_line(text, &at);
    if (!magic || !magic->starts_with(kMagic))
        throw Error(path, "not a legacy VTK file: no '# vtk DataFile Version' line");
    std::optional<std::string_view> title = next_line(text, &at);
    std::optional<std::string_view> encoding = next_line(text, &at);
    if (!title || !encoding) throw Error(path, "truncated header");
    LegacyHeader h;
    std::string kind = lowercase(trim(*encoding));
    if (kind != "ascii" && kind != "binary")
        throw Error(path, str_cat("encoding ", quoted_excerpt(trim(*encoding)),
                                  " must be ASCII or BINARY"));
    h.binary = kind == "binary";

    bool structured_points = false, scalars = false;
    std::optional<std::int64_t> points;
    while (std::optional<std::string_view> line = next_line(text, &at)) {
        std::vector<std::string_view> words = split_words(*line);
        if (words.empty()) continue;
        std::string keyword = lowercase(words[0]);
        std::string_view rest = trim(line->substr(words[0].size()));
        if (scalars) {
            // LOOKUP_TABLE NAME ends the header; without it the values start here.
            if (keyword == "lookup_table" && !h.color) {
                h.data_offset = at;
            } else {
                h.data_offset = std::size_t(line->data() - text.data());
            }
            if (!h.dims) throw Error(path, "header has no DIMENSIONS line");
            if (h.dims->at(0) * h.dims->at(1) * h.dims->at(2) != *points)
                throw Error(path, str_cat("POINT_DATA ", *points, " is not the ",
                                          h.dims->at(0), "x", h.dims->at(1), "x",
                                          h.dims->at(2), " points of DIMENSIONS"));
            return h;
        }
        if (keyword == "dataset") {
            if (words.size() != 2 || lowercase(words[1]) != "structured_points")
                throw Error(path, str_cat("DATASET ", quoted_excerpt(rest),
                                          " is not read (only STRUCTURED_POINTS)"));
            structured_points = true;
        } else if (!structured_points) {
            throw Error(path, str_cat("header has ", quoted_excerpt(words[0]),
                                      " before DATASET STRUCTURED_POINTS"));
        } else if (keyword == "dimensions") {
            h.dims = int_values(path, "DIMENSIONS", rest);
            if (h.dims->size() != 3)
                throw Error(path, str_cat("DIMENSIONS ", quoted_excerpt(rest),
                                          " must be 3 integers"));
            checked_volume_bytes(path, h.dims->at(0), h.dims->at(1), h.dims->at(2),
                                 VoxelType::Float32);
        } else if (keyword == "spacing" || keyword == "aspect_ratio") {
            h.spacing = parse_spacing(path, words[0], rest);
        } else if (keyword == "origin") {
            std::vector<double> origin = double_values(path, "ORIGIN", rest);
            if (origin.size() != 3)
                throw Error(
                    path, str_cat("ORIGIN ", quoted_excerpt(rest), " must be 3 numbers"));
        } else if (keyword == "point_data") {
            points = int_value(path, "POINT_DATA", rest);
        } else if (keyword == "scalars") {
            if (!points) throw Error(path, "SCALARS come before POINT_DATA");
            if (words.size() < 3 || words.size() > 4)
                throw Error(path, str_cat("SCALARS ", quoted_excerpt(rest),
                                          " must be NAME TYPE [COMPONENTS]"));
            h.type = parse_type(path, words[2]);
            if (words.size() == 4 && int_value(path, "SCALARS components", words[3]) != 1)
                throw Error(path, str_cat("SCALARS with ", quoted_excerpt(words[3]),
                                          " components are not read (only 1)"));
            scalars = true;
        } else if (keyword == "color_scalars") {
            // What VTK writes for unsigned char scalars: no type, no lookup table.
            if (!points) throw Error(path, "COLOR_SCALARS come before POINT_DATA");
            if (words.size() != 3 ||
                int_value(path, "COLOR_SCALARS components", words[2]) != 1)
                throw Error(path, str_cat("COLOR_SCALARS ", quoted_excerpt(rest),
                                          " must be NAME 1 (one component)"));
            h.type = StoredType::UInt8;
            h.color = scalars = true;
        } else {
            throw Error(path, str_cat(quoted_excerpt(words[0]),
                                      " is not read (only the SCALARS of POINT_DATA)"));
        }
    }
    throw Error(path, scalars ? "truncated header: no values after SCALARS"
                              : "header has no POINT_DATA SCALARS");
}

}  // namespace

bool sniff_legacy_vtk(std::span<const std::byte> head, std::uint64_t) {
    return head.size() >= kMagic.size() &&
           std::memcmp(head.data(), kMagic.data(), kMagic.size()) == 0;
}

Volume read_legacy_vtk(const std::string& path, const ReadOptions& options,
                       FileList* files) {
    note_read(files, path);
    std::uint64_t size = file_size(path);
    LegacyHeader h = parse_header(path, size);
    const std::vector<std::int64_t>& d = *h.dims;
    Volume volume =
        allocate_volume(path, d[0], d[1], d[2], converted_type(h.type), options);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    in.seekg(std::streamoff(h.data_offset));
    if (h.binary)
        read_stored_voxels(in, path, volume, h.type, ByteOrder::Big);
    else
        read_text_voxels(in, path, volume, h.type, {h.color ? 255.0 : 1.0, 0.0});
    volume.set_spacing(h.spacing);
    return volume;
}

void write_legacy_vtk(const Volume& volume, const std::string& path,
                      const WriteOptions&) {
    Vec3i d = volume.dims();
    Vec3f s = volume.spacing();
    AtomicFile file(path);
    file.stream() << str_cat(
        "# vtk DataFile Version 3.0\nVolVis volume\nBINARY\n",
        "DATASET STRUCTURED_POINTS\nDIMENSIONS ", d.x, " ", d.y, " ", d.z, "\nSPACING ",
        exact_float_text(s.x), " ", exact_float_text(s.y), " ", exact_float_text(s.z),
        "\nORIGIN 0 0 0\nPOINT_DATA ", volume.voxel_count(), "\nSCALARS scalars ",
        type_name(volume.type()), " 1\nLOOKUP_TABLE default\n");
    write_voxels(file.stream(), volume, ByteOrder::Big);
    file.stream() << "\n";
    file.commit();
}

FileList legacy_vtk_output_files(const std::string& path, const WriteOptions&) {
    return {path};
}

}  // namespace volvis::io
