#include "volvis/io/nrrd.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include "volvis/io/gzip.h"
#include "volvis/io/header_fields.h"
#include "volvis/io/raw_source.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

enum class Encoding { Raw, Gzip };

// The fields of a header as written, before they are checked against each other.
struct NrrdHeader {
    std::optional<std::int64_t> dimension;
    std::optional<StoredType> type;
    std::vector<std::int64_t> sizes;
    std::optional<ByteOrder> endian;
    std::optional<Encoding> encoding;
    std::vector<double> spacings;  // NaN where unknown
    // The vectors of "space directions", nullopt for "none".
    std::vector<std::optional<std::vector<double>>> directions;
    std::optional<std::string> space;  // "space", lower case
    std::optional<std::vector<double>> space_origin;
    std::optional<std::string> data_file;
    std::int64_t line_skip = 0;
    std::int64_t byte_skip = 0;
    // Set when a blank line ends the header: where attached data begins.
    std::optional<std::uint64_t> attached_data_offset;
};

// The standard fields that carry nothing a Volume holds, spaces removed.
// clang-format off
constexpr std::string_view kIgnoredFields[] = {
    "content", "number", "blocksize", "spacedimension", "spaceunits", "measurementframe",
    "thicknesses", "axismins", "axismaxs", "centers", "centerings", "labels", "units",
    "kinds", "min", "max", "oldmin", "oldmax", "sampleunits"};
// clang-format on

bool is_ignored_field(std::string_view field) {
    return std::ranges::find(kIgnoredFields, field) != std::end(kIgnoredFields);
}

// The type names of the NRRD specification (NRRD0005), every alias of each.
std::optional<StoredType> nrrd_stored_type(std::string_view name) {
    struct Aliases {
        StoredType type;
        std::vector<std::string_view> names;
    };
    static const Aliases kTypes[] = {
        {StoredType::Int8, {"signed char", "int8", "int8_t"}},
        {StoredType::UInt8, {"uchar", "unsigned char", "uint8", "uint8_t"}},
        {StoredType::Int16,
         {"short", "short int", "signed short", "signed short int", "int16", "int16_t"}},
        {StoredType::UInt16,
         {"ushort", "unsigned short", "unsigned short int", "uint16", "uint16_t"}},
        {StoredType::Int32, {"int", "signed int", "int32", "int32_t"}},
        {StoredType::UInt32, {"uint", "unsigned int", "uint32", "uint32_t"}},
        {StoredType::Int64,
         {"longlong", "long long", "long long int", "signed long long",
          "signed long long int", "int64", "int64_t"}},
        {StoredType::UInt64,
         {"ulonglong", "unsigned long long", "unsigned long long int", "uint64",
          "uint64_t"}},
        {StoredType::Float32, {"float"}},
        {StoredType::Float64, {"double"}}};
    std::string n = lowercase(name);
    for (const Aliases& aliases : kTypes)
        if (std::ranges::find(aliases.names, n) != aliases.names.end())
            return aliases.type;
    return std::nullopt;
}

[[noreturn]] void throw_field(const std::string& path, std::string_view field,
                              std::string_view problem) {
    throw Error(path, str_cat("field '", field, "': ", problem));
}

std::string field_label(std::string_view field) { return str_cat("field '", field, "'"); }

std::int64_t int_field(const std::string& path, std::string_view field,
                       std::string_view value) {
    return int_value(path, field_label(field), value);
}

std::vector<std::int64_t> int_list(const std::string& path, std::string_view field,
                                   std::string_view value) {
    return int_values(path, field_label(field), value);
}

std::vector<double> double_list(const std::string& path, std::string_view field,
                                std::string_view value) {
    return double_values(path, field_label(field), value);
}

// The numbers of one "(x,y,z)" vector that starts at value[*at]; moves *at past it.
std::vector<double> vector_at(const std::string& path, std::string_view field,
                              std::string_view value, std::size_t* at) {
    std::size_t i = *at, close = value.find(')', i);
    if (value[i] != '(' || close == value.npos)
        throw_field(
            path, field,
            str_cat("expected '(x,y,z)'", field == "space directions" ? " or 'none'" : "",
                    " at ", quoted_excerpt(value.substr(i))));
    std::vector<double> components;
    std::string_view inside = value.substr(i + 1, close - i - 1);
    for (std::size_t start = 0; start <= inside.size();) {
        std::size_t comma = std::min(inside.find(',', start), inside.size());
        std::optional<double> d = parse_double(trim(inside.substr(start, comma - start)));
        if (!d || !std::isfinite(*d))
            throw_field(path, field,
                        str_cat(quoted_excerpt(inside), " is not a vector of numbers"));
        components.push_back(*d);
        start = comma + 1;
    }
    *at = close + 1;
    return components;
}

// "(1,0,0) (0,0.5,0) none ...": the vector of each axis, nullopt for "none".
std::vector<std::optional<std::vector<double>>> directions(const std::string& path,
                                                           std::string_view value) {
    std::vector<std::optional<std::vector<double>>> vectors;
    for (std::size_t i = 0; (i = value.find_first_not_of(" \t", i)) != value.npos;) {
        if (value.substr(i).starts_with("none")) {
            vectors.push_back(std::nullopt);
            i += 4;
            continue;
        }
        vectors.push_back(vector_at(path, "space directions", value, &i));
    }
    return vectors;
}

double vector_length(const std::vector<double>& v) {
    double squares = 0;
    for (double d : v) squares += d * d;
    return std::sqrt(squares);
}

Encoding parse_encoding(const std::string& path, std::string_view value) {
    std::string name = lowercase(value);
    if (name == "raw") return Encoding::Raw;
    if (name == "gzip" || name == "gz") return Encoding::Gzip;
    throw_field(
        path, "encoding",
        str_cat(quoted_excerpt(value), " is not supported (supported: raw, gzip)"));
}

// Applies one "field: value" line to the header; false if the field is unknown.
bool parse_field(NrrdHeader& h, const std::string& path, const std::string& field,
                 std::string_view value) {
    if (field == "dimension") {
        h.dimension = int_field(path, field, value);
    } else if (field == "type") {
        h.type = nrrd_stored_type(value);
        if (!h.type)
            throw_field(path, field,
                        str_cat(quoted_excerpt(value),
                                " is not supported (supported: the signed and unsigned "
                                "integers of 8 to 64 bits, float, double)"));
    } else if (field == "sizes") {
        h.sizes = int_list(path, field, value);
    } else if (field == "endian") {
        std::string order = lowercase(value);
        if (order != "little" && order != "big")
            throw_field(path, field,
                        str_cat(quoted_excerpt(value), " is not little or big"));
        h.endian = parse_byte_order(order);
    } else if (field == "encoding") {
        h.encoding = parse_encoding(path, value);
    } else if (field == "spacings") {
        h.spacings = double_list(path, field, value);
    } else if (field == "spacedirections") {
        h.directions = directions(path, value);
    } else if (field == "space") {
        h.space = lowercase(value);
    } else if (field == "spaceorigin") {
        std::size_t at = value.find_first_not_of(" \t");
        if (at == value.npos) throw_field(path, "space origin", "is empty");
        h.space_origin = vector_at(path, "space origin", value, &at);
    } else if (field == "datafile") {
        if (value.starts_with("LIST") || value.find('%') != value.npos)
            throw_field(path, "data file",
                        "data split over several files is not supported");
        h.data_file = std::string(value);
    } else if (field == "lineskip") {
        h.line_skip = int_field(path, "line skip", value);
        if (h.line_skip < 0) throw_field(path, "line skip", "must not be negative");
    } else if (field == "byteskip") {
        h.byte_skip = int_field(path, "byte skip", value);
        if (h.byte_skip < -1) throw_field(path, "byte skip", "must be -1 or more");
    } else {
        return is_ignored_field(field);
    }
    return true;
}

// Field names are matched without case or spaces: "data file", "datafile", "DataFile".
std::string normalized_field(std::string_view name) {
    std::string field;
    for (char c : lowercase(name))
        if (c != ' ') field += c;
    return field;
}

void parse_line(NrrdHeader& h, std::set<std::string>& seen, const std::string& path,
                std::string_view line, int number) {
    if (line.starts_with('#') || trim(line).empty()) return;
    std::size_t colon = line.find(':');
    if (colon != line.npos && line.substr(colon).starts_with(":=")) return;  // key/value
    if (colon == line.npos || !line.substr(colon).starts_with(": "))
        throw Error(path, str_cat("line ", number, ": expected 'field: value', found ",
                                  quoted_excerpt(line)));
    std::string_view name = line.substr(0, colon);
    std::string field = normalized_field(name);
    if (!is_ignored_field(field) && !seen.insert(field).second)
        throw Error(path, str_cat("field ", quoted_excerpt(name), " appears twice"));
    if (!parse_field(h, path, field, trim(line.substr(colon + 2))))
        throw Error(path,
                    str_cat("line ", number, ": unknown field ", quoted_excerpt(name)));
}

bool is_magic(std::string_view line) {
    return line.size() == 8 && line.starts_with("NRRD000") && line[7] >= '1' &&
           line[7] <= '5';
}

NrrdHeader parse_header(const std::string& path, std::uint64_t size) {
    std::string text = read_header_text(path, size);
    std::size_t pos = 0;
    std::optional<std::string_view> first = next_line(text, &pos);
    if (!first) pos = text.size();  // a file of one line, without a newline
    if (!is_magic(first.value_or(text)))
        throw Error(path, "not a NRRD file: the first line is not NRRD0001 .. NRRD0005");
    NrrdHeader header;
    std::set<std::string> seen;
    for (int number = 2;; ++number) {
        std::optional<std::string_view> line = next_line(text, &pos);
        if (!line) {
            if (text.size() < size)
                throw Error(path, "no blank line ends the header within its first 1 MiB");
            parse_line(header, seen, path, std::string_view(text).substr(pos), number);
            break;  // the header ends with the file: a detached header
        }
        if (trim(*line).empty()) {
            header.attached_data_offset = pos;
            break;
        }
        parse_line(header, seen, path, *line, number);
    }
    return header;
}

// What a checked header says about the voxels.
struct NrrdLayout {
    std::array<std::int64_t, 3> dims{};
    StoredType stored = StoredType::UInt8;
    VoxelType type = VoxelType::UInt8;  // converted_type(stored)
    ByteOrder order = ByteOrder::Little;
    Encoding encoding = Encoding::Raw;
    Vec3f spacing{1.f, 1.f, 1.f};
    std::optional<Orientation> orientation;
};

template <typename T>
T required(const std::optional<T>& value, const std::string& path,
           std::string_view field) {
    if (!value) throw Error(path, str_cat("header lacks the '", field, "' field"));
    return *value;
}

// The spacing of the spatial axis `axis` of the header (which may have a leading extra
// axis).
float axis_spacing(const NrrdHeader& h, const std::string& path, std::size_t axis) {
    double spacing = 1.0;
    if (!h.directions.empty()) {
        if (!h.directions[axis])
            throw_field(path, "space directions", "a spatial axis has direction 'none'");
        spacing = vector_length(*h.directions[axis]);
    } else if (!h.spacings.empty() && !std::isnan(h.spacings[axis])) {
        spacing = h.spacings[axis];
    }
    auto f = float(spacing);
    if (!std::isfinite(f) || f <= 0.f)
        throw Error(path, str_cat("spacing ", spacing, " of axis ", axis,
                                  " must be finite and positive"));
    return f;
}

// How a space's x and y run against LPS (+1 along, -1 against), and whether it is a
// patient's; nullopt for spaces of another dimension (time) or unknown names.
struct SpaceFrame {
    double x_sign = 1.0, y_sign = 1.0;
    bool patient = true;
};

std::optional<SpaceFrame> space_frame(const std::string& space) {
    if (space == "left-posterior-superior" || space == "lps") return SpaceFrame{};
    if (space == "right-anterior-superior" || space == "ras")
        return SpaceFrame{-1.0, -1.0, true};
    if (space == "left-anterior-superior" || space == "las")
        return SpaceFrame{1.0, -1.0, true};
    if (space == "scanner-xyz" || space == "3d-right-handed" || space == "3d-left-handed")
        return SpaceFrame{1.0, 1.0, false};
    return std::nullopt;
}

// The orientation of the spatial axes (from `first`, their directions checked by
// axis_spacing()) in a 3-D space; nullopt without space directions or a known space.
std::optional<Orientation> orientation_of(const NrrdHeader& h, std::size_t first) {
    if (!h.space || h.directions.empty()) return std::nullopt;
    std::optional<SpaceFrame> frame = space_frame(*h.space);
    if (!frame) return std::nullopt;
    auto in_lps = [&](const std::vector<double>& v) {
        return Vec3d(frame->x_sign * v[0], frame->y_sign * v[1], v[2]);
    };
    Orientation orientation;
    orientation.patient = frame->patient;
    for (std::size_t a = 0; a < 3; ++a) {
        const std::vector<double>& v = *h.directions[first + a];
        if (v.size() != 3) return std::nullopt;
        orientation.axes[a] = in_lps(v) * (1.0 / vector_length(v));
    }
    if (h.space_origin) {
        if (h.space_origin->size() != 3) return std::nullopt;
        orientation.origin = in_lps(*h.space_origin);
    }
    return orientation;
}

void check_axis_count(const std::string& path, std::string_view field, std::size_t count,
                      std::int64_t dimension) {
    if (count != std::size_t(dimension))
        throw_field(path, field,
                    str_cat("has ", count, " entries for dimension ", dimension));
}

NrrdLayout check_header(const NrrdHeader& h, const std::string& path) {
    NrrdLayout layout;
    std::int64_t dimension = required(h.dimension, path, "dimension");
    layout.stored = required(h.type, path, "type");
    layout.type = converted_type(layout.stored);
    layout.encoding = required(h.encoding, path, "encoding");
    if (dimension < 2 || dimension > 4)
        throw Error(
            path, str_cat("dimension ", dimension, " is not supported (only 2, 3, or 4 ",
                          "with a first axis of size 1)"));
    if (h.sizes.empty()) throw Error(path, "header lacks the 'sizes' field");
    check_axis_count(path, "sizes", h.sizes.size(), dimension);
    if (dimension == 4 && h.sizes[0] != 1)
        throw Error(path, str_cat("holds ", h.sizes[0],
                                  " values per voxel (dimension 4); VolVis reads one "
                                  "scalar volume: take one with `unu slice -a 0 -p N`"));
    if (!h.spacings.empty())
        check_axis_count(path, "spacings", h.spacings.size(), dimension);
    if (!h.directions.empty())
        check_axis_count(path, "space directions", h.directions.size(), dimension);
    // A 2-D image is a volume of one slice.
    std::size_t first = dimension == 4 ? 1 : 0, axes = dimension == 2 ? 2 : 3;
    layout.dims[2] = 1;
    for (std::size_t a = 0; a < axes; ++a) {
        layout.dims[a] = h.sizes[first + a];
        layout.spacing[int(a)] = axis_spacing(h, path, first + a);
    }
    // A 2-D image's plane has no place in a 3-D space of its own.
    if (axes == 3) layout.orientation = orientation_of(h, first);
    if (stored_size(layout.stored) > 1) layout.order = required(h.endian, path, "endian");
    if (layout.encoding == Encoding::Gzip && h.byte_skip != 0)
        throw_field(path, "byte skip", "is not supported with gzip encoding");
    if (!h.data_file && !h.attached_data_offset)
        throw Error(
            path, "no data: the header names no data file and no blank line follows it");
    return layout;
}

// Where the voxel data is, after "line skip" lines but before "byte skip" bytes.
struct DataStart {
    std::string path;
    std::uint64_t file_size = 0;
    std::uint64_t offset = 0;
};

DataStart locate_data(const NrrdHeader& h, const std::string& path, std::uint64_t size,
                      std::ifstream& in, FileList* files) {
    DataStart start{path, size, h.attached_data_offset.value_or(0)};
    if (h.data_file) {
        start.path = path_beside(path, *h.data_file);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(start.path, ec))
            throw Error(path, str_cat("data file '", start.path, "' does not exist"));
        start.file_size = file_size(start.path);
        start.offset = 0;
        note_read(files, start.path);
    }
    in.open(start.path, std::ios::binary);
    if (!in) throw Error(start.path, "cannot open");
    in.seekg(std::streamoff(start.offset));
    for (std::int64_t i = 0; i < h.line_skip; ++i)
        if (!in.ignore(std::numeric_limits<std::streamsize>::max(), '\n') || in.eof())
            throw Error(start.path, str_cat("line skip ", h.line_skip,
                                            " passes the end of the file"));
    start.offset = std::uint64_t(in.tellg());
    return start;
}

Volume read_raw_data(const NrrdHeader& h, const NrrdLayout& layout,
                     const std::string& path, const DataStart& start, std::ifstream& in,
                     const ReadOptions& options) {
    std::uint64_t bytes = stored_volume_bytes(path, layout.dims[0], layout.dims[1],
                                              layout.dims[2], layout.stored);
    std::uint64_t skip =
        locate_voxel_data(start.path, start.file_size - start.offset, h.byte_skip, bytes);
    Volume volume = allocate_volume(path, layout.dims[0], layout.dims[1], layout.dims[2],
                                    layout.type, options);
    in.seekg(std::streamoff(start.offset + skip));
    read_stored_voxels(in, start.path, volume, layout.stored, layout.order);
    return volume;
}

Volume read_gzip_data(const NrrdLayout& layout, const std::string& path,
                      const DataStart& start, std::ifstream& in,
                      const ReadOptions& options) {
    std::uint64_t bytes = stored_volume_bytes(path, layout.dims[0], layout.dims[1],
                                              layout.dims[2], layout.stored);
    std::uint64_t compressed = start.file_size - start.offset;
    if (bytes > max_inflated_size(compressed))
        throw Error(start.path,
                    str_cat("truncated: ", compressed,
                            " bytes of compressed data cannot hold the ", bytes,
                            " bytes of voxel data the header promises"));
    Volume volume = allocate_volume(path, layout.dims[0], layout.dims[1], layout.dims[2],
                                    layout.type, options);
    if (layout.stored == stored_type_of(layout.type)) {
        inflate_exact(in, start.path, volume.bytes());
        finish_voxels(volume, layout.order);
        return volume;
    }
    check_memory_budget(path, volume.byte_size() + bytes, options);
    std::vector<std::byte> stored(bytes);
    inflate_exact(in, start.path, stored);
    convert_voxels(stored, start.path, volume, layout.stored, layout.order);
    return volume;
}

std::string_view nrrd_type_name(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return "unsigned char";
        case VoxelType::UInt16:
            return "unsigned short";
        case VoxelType::Int16:
            return "short";
        case VoxelType::Float32:
            break;
    }
    return "float";
}

std::string vector_text(Vec3d v) {
    return str_cat("(", exact_double_text(v.x), ",", exact_double_text(v.y), ",",
                   exact_double_text(v.z), ")");
}

// The spacing as "spacings", or with an orientation as "space directions" (the axes
// times the spacing) and "space origin": NRRD allows only one of the two.
std::string geometry_text(const Volume& volume) {
    Vec3f s = volume.spacing();
    if (!volume.orientation())
        return str_cat("spacings: ", exact_float_text(s.x), " ", exact_float_text(s.y),
                       " ", exact_float_text(s.z), "\n");
    const Orientation& o = *volume.orientation();
    auto direction = [&](int a) {
        return vector_text(o.axes[std::size_t(a)] * double(s[a]));
    };
    return str_cat("space: ", o.patient ? "left-posterior-superior" : "scanner-xyz", "\n",
                   "space directions: ", direction(0), " ", direction(1), " ",
                   direction(2), "\n", "space origin: ", vector_text(o.origin), "\n");
}

std::string header_text(const Volume& volume, bool gzip, const std::string* data_file) {
    Vec3i d = volume.dims();
    std::string text = str_cat(
        "NRRD0004\n", "# Written by VolVis\n", "type: ", nrrd_type_name(volume.type()),
        "\n", "dimension: 3\n", "sizes: ", d.x, " ", d.y, " ", d.z, "\n",
        geometry_text(volume), "kinds: domain domain domain\n", "endian: little\n",
        "encoding: ", gzip ? "gzip" : "raw", "\n");
    if (data_file) return text + "data file: " + *data_file + "\n";
    return text + "\n";  // the blank line before attached data
}

// The name of the data file a detached header names: NAME.raw (.raw.gz) for NAME.nhdr.
std::string detached_data_name(const std::string& path, const WriteOptions& options) {
    return std::filesystem::path(path).stem().string() +
           (options.gzip ? ".raw.gz" : ".raw");
}

void write_data(std::ostream& out, const Volume& volume, bool gzip) {
    if (!gzip) return write_voxels(out, volume, ByteOrder::Little);
    write_deflated(out, Container::Gzip,
                   [&](std::ostream& s) { write_voxels(s, volume, ByteOrder::Little); });
}

}  // namespace

bool sniff_nrrd(std::span<const std::byte> head, std::uint64_t) {
    if (head.size() < 8) return false;
    std::string_view start(reinterpret_cast<const char*>(head.data()), 8);
    return is_magic(start);
}

std::optional<RawSource> locate_nrrd(const std::string& path, const ReadOptions&) {
    std::uint64_t size = file_size(path);
    NrrdHeader header = parse_header(path, size);
    NrrdLayout layout = check_header(header, path);
    if (layout.encoding != Encoding::Raw || layout.stored != stored_type_of(layout.type))
        return std::nullopt;
    std::ifstream in;
    DataStart start = locate_data(header, path, size, in, nullptr);
    std::uint64_t bytes = checked_volume_bytes(path, layout.dims[0], layout.dims[1],
                                               layout.dims[2], layout.type);
    std::uint64_t skip = locate_voxel_data(start.path, start.file_size - start.offset,
                                           header.byte_skip, bytes);
    const Vec3i dims{int(layout.dims[0]), int(layout.dims[1]), int(layout.dims[2])};
    return RawSource{
        {start.path},
        {dims, layout.type, layout.order, start.offset + skip, layout.spacing},
        layout.orientation};
}

Volume read_nrrd(const std::string& path, const ReadOptions& options, FileList* files) {
    note_read(files, path);
    std::uint64_t size = file_size(path);
    NrrdHeader header = parse_header(path, size);
    NrrdLayout layout = check_header(header, path);
    std::ifstream in;
    DataStart start = locate_data(header, path, size, in, files);
    Volume volume = layout.encoding == Encoding::Raw
                        ? read_raw_data(header, layout, path, start, in, options)
                        : read_gzip_data(layout, path, start, in, options);
    volume.set_spacing(layout.spacing);
    volume.set_orientation(layout.orientation);
    return volume;
}

void write_nrrd(const Volume& volume, const std::string& path,
                const WriteOptions& options) {
    if (!writes_format(path, options, ".nhdr")) {
        AtomicFile file(path);
        file.stream() << header_text(volume, options.gzip, nullptr);
        write_data(file.stream(), volume, options.gzip);
        file.commit();
        return;
    }
    std::string data_name = detached_data_name(path, options);
    AtomicFile data(path_beside(path, data_name));
    write_data(data.stream(), volume, options.gzip);
    data.commit();
    AtomicFile header(path);
    header.stream() << header_text(volume, options.gzip, &data_name);
    header.commit();
}

FileList nrrd_output_files(const std::string& path, const WriteOptions& options) {
    if (!writes_format(path, options, ".nhdr")) return {path};
    return {path_beside(path, detached_data_name(path, options)), path};
}

}  // namespace volvis::io
