#include "volvis/io/metaimage.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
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

// The keys of a header as written, before they are checked against each other.
struct MetaHeader {
    std::optional<std::string> object_type;
    std::optional<std::int64_t> ndims;
    std::vector<std::int64_t> dim_size;
    std::vector<double> element_spacing;
    std::vector<double> element_size;
    std::vector<double> transform_matrix;  // the i, j and k axes, one after the other
    std::vector<double> offset;
    std::optional<std::string> anatomical_orientation;
    std::optional<StoredType> type;
    bool msb = false;
    bool binary = true;
    bool compressed = false;
    std::optional<std::int64_t> compressed_size;
    std::int64_t header_size = 0;
    std::int64_t channels = 1;
    std::string data_file;            // "LOCAL" or a file name
    std::uint64_t end_of_header = 0;  // where LOCAL data begins
};

// The scalar element types of MetaIO (metaTypes.h), where MET_LONG has 4 bytes.
struct ElementTypeName {
    std::string_view name;
    StoredType type;
};
constexpr ElementTypeName kElementTypes[] = {
    {"MET_CHAR", StoredType::Int8},       {"MET_UCHAR", StoredType::UInt8},
    {"MET_SHORT", StoredType::Int16},     {"MET_USHORT", StoredType::UInt16},
    {"MET_INT", StoredType::Int32},       {"MET_UINT", StoredType::UInt32},
    {"MET_LONG", StoredType::Int32},      {"MET_ULONG", StoredType::UInt32},
    {"MET_LONG_LONG", StoredType::Int64}, {"MET_ULONG_LONG", StoredType::UInt64},
    {"MET_FLOAT", StoredType::Float32},   {"MET_DOUBLE", StoredType::Float64}};

std::string_view element_type_name(VoxelType type) {
    for (const ElementTypeName& t : kElementTypes)
        if (t.type == stored_type_of(type)) return t.name;
    return "MET_FLOAT";
}

[[noreturn]] void throw_key(const std::string& path, std::string_view key,
                            std::string_view problem) {
    throw Error(path, str_cat(key, ": ", problem));
}

bool bool_value(const std::string& path, std::string_view key, std::string_view value) {
    std::string v = lowercase(value);
    if (v == "true" || v == "t" || v == "1") return true;
    if (v == "false" || v == "f" || v == "0") return false;
    throw_key(path, key, str_cat(quoted_excerpt(value), " is not True or False"));
}

StoredType element_type(const std::string& path, std::string_view value) {
    for (const ElementTypeName& t : kElementTypes)
        if (value == t.name) return t.type;
    throw_key(path, "ElementType",
              str_cat(quoted_excerpt(value),
                      " is not supported (supported: MET_CHAR, MET_UCHAR, MET_SHORT, "
                      "MET_USHORT, MET_INT, MET_UINT, MET_LONG, MET_ULONG, "
                      "MET_LONG_LONG, MET_ULONG_LONG, MET_FLOAT, MET_DOUBLE)"));
}

// Applies one "Key = Value" line; keys are matched without regard to case.
void parse_key(MetaHeader& h, const std::string& path, std::string_view key,
               std::string_view value) {
    std::string k = lowercase(key);
    if (k == "objecttype")
        h.object_type = std::string(value);
    else if (k == "ndims")
        h.ndims = int_value(path, key, value);
    else if (k == "dimsize")
        h.dim_size = int_values(path, key, value);
    else if (k == "elementspacing")
        h.element_spacing = double_values(path, key, value);
    else if (k == "elementsize")
        h.element_size = double_values(path, key, value);
    else if (k == "transformmatrix" || k == "rotation" || k == "orientation")
        h.transform_matrix = double_values(path, key, value);
    else if (k == "offset" || k == "position" || k == "origin")
        h.offset = double_values(path, key, value);
    else if (k == "anatomicalorientation")
        h.anatomical_orientation = std::string(value);
    else if (k == "elementtype")
        h.type = element_type(path, value);
    else if (k == "elementbyteordermsb" || k == "binarydatabyteordermsb")
        h.msb = bool_value(path, key, value);
    else if (k == "binarydata")
        h.binary = bool_value(path, key, value);
    else if (k == "compresseddata")
        h.compressed = bool_value(path, key, value);
    else if (k == "compresseddatasize")
        h.compressed_size = int_value(path, key, value);
    else if (k == "headersize")
        h.header_size = int_value(path, key, value);
    else if (k == "elementnumberofchannels")
        h.channels = int_value(path, key, value);
    else if (k == "elementdatafile")
        h.data_file = std::string(value);
}

MetaHeader parse_header(const std::string& path, std::uint64_t size) {
    std::string text = read_header_text(path, size);
    MetaHeader header;
    std::size_t pos = 0;
    for (int number = 1; header.data_file.empty(); ++number) {
        std::optional<std::string_view> line = next_line(text, &pos);
        if (!line && pos < text.size()) {
            line =
                std::string_view(text).substr(pos);  // the last line, without a newline
            pos = text.size();
        }
        if (!line) {
            if (text.size() < size)
                throw Error(
                    path, "no ElementDataFile line within the first 1 MiB of the header");
            throw Error(path, "no data: the header ends without an ElementDataFile line");
        }
        if (trim(*line).empty()) continue;
        std::size_t equals = line->find('=');
        if (equals == line->npos)
            throw Error(path, str_cat("line ", number, ": expected 'Key = Value', found ",
                                      quoted_excerpt(*line)));
        parse_key(header, path, trim(line->substr(0, equals)),
                  trim(line->substr(equals + 1)));
    }
    header.end_of_header = pos;
    return header;
}

// What a checked header says about the voxels.
struct MetaLayout {
    std::int64_t dims[3] = {};
    StoredType stored = StoredType::UInt8;
    VoxelType type = VoxelType::UInt8;  // converted_type(stored)
    ByteOrder order = ByteOrder::Little;
    Vec3f spacing{1.f, 1.f, 1.f};
    std::optional<Orientation> orientation;
};

// MetaIO names each axis by the patient side it comes from ("RAI" for the identity: i
// runs from right to left), VolVis by the side it goes to ("LPS").
std::string opposite_letters(std::string_view code) {
    std::string opposite;
    for (char c : lowercase(code)) {
        constexpr std::string_view kFrom = "rlapis", kTo = "LRPASI";
        std::size_t at = kFrom.find(c);
        opposite += at == kFrom.npos ? '?' : kTo[at];
    }
    return opposite;
}

// TransformMatrix (the directions of the i, j and k axes, as ITK writes them), else the
// axes AnatomicalOrientation names, and Offset, in ITK's LPS space. Nullopt for a header
// with none of them; not a patient's frame where AnatomicalOrientation is unknown
// ("???").
std::optional<Orientation> checked_orientation(const MetaHeader& h,
                                               const std::string& path) {
    if (h.transform_matrix.empty() && h.offset.empty() && !h.anatomical_orientation)
        return std::nullopt;
    Orientation o;
    std::optional<std::array<Vec3d, 3>> named;
    if (h.anatomical_orientation)
        named = axes_of_code(opposite_letters(*h.anatomical_orientation));
    o.patient = !h.anatomical_orientation || named.has_value();
    // A 2-D image's matrix and offset have two axes: its plane is z = 0, its normal z.
    const auto n = std::size_t(h.ndims.value_or(3));
    if (!h.transform_matrix.empty()) {
        if (h.transform_matrix.size() != n * n)
            throw_key(path, "TransformMatrix",
                      str_cat("has ", h.transform_matrix.size(), " values, not ", n * n));
        for (std::size_t a = 0; a < n; ++a) {
            const double* v = &h.transform_matrix[n * a];
            Vec3d axis(v[0], v[1], n == 3 ? v[2] : 0.0);
            double norm = length(axis);
            if (!std::isfinite(norm) || norm < 1e-12)
                throw_key(path, "TransformMatrix",
                          str_cat("axis ", a, " has no direction"));
            o.axes[a] = axis * (1.0 / norm);
        }
        if (n == 2) o.axes[2] = Vec3d(0.0, 0.0, 1.0);
    } else if (named) {
        o.axes = *named;
    }
    if (!h.offset.empty()) {
        if (h.offset.size() != n)
            throw_key(path, "Offset",
                      str_cat("has ", h.offset.size(), " values, not ", n));
        o.origin = {h.offset[0], h.offset[1], n == 3 ? h.offset[2] : 0.0};
    }
    return o;
}

Vec3f checked_spacing(const MetaHeader& h, const std::string& path) {
    bool have_spacing = !h.element_spacing.empty();
    const std::vector<double>& values = have_spacing ? h.element_spacing : h.element_size;
    std::string_view key = have_spacing ? "ElementSpacing" : "ElementSize";
    if (values.empty()) return {1.f, 1.f, 1.f};
    if (values.size() != std::size_t(*h.ndims))
        throw_key(path, key,
                  str_cat("has ", values.size(), " values for NDims = ", *h.ndims));
    Vec3f spacing{1.f, 1.f, 1.f};
    for (int a = 0; a < *h.ndims; ++a) {
        spacing[a] = float(values[a]);
        if (!std::isfinite(spacing[a]) || spacing[a] <= 0.f)
            throw_key(path, key, str_cat(values[a], " is not a finite positive spacing"));
    }
    return spacing;
}

MetaLayout check_header(const MetaHeader& h, const std::string& path) {
    if (h.object_type && lowercase(*h.object_type) != "image")
        throw_key(path, "ObjectType",
                  str_cat(quoted_excerpt(*h.object_type), " is not Image"));
    if (!h.ndims) throw Error(path, "header lacks NDims");
    if (*h.ndims == 4 && h.dim_size.size() == 4)
        throw_key(path, "NDims",
                  str_cat("4: the file holds ", h.dim_size[3],
                          " volumes; VolVis reads one 3-D volume (NDims = 3), such as "
                          "one extracted with ITK's ExtractImageFilter"));
    if (*h.ndims != 2 && *h.ndims != 3)
        throw_key(path, "NDims", str_cat(*h.ndims, " is not supported (only 2 and 3)"));
    if (h.dim_size.size() != std::size_t(*h.ndims))
        throw_key(path, "DimSize",
                  str_cat("has ", h.dim_size.size(), " values for NDims = ", *h.ndims));
    if (!h.type) throw Error(path, "header lacks ElementType");
    if (h.channels != 1)
        throw_key(path, "ElementNumberOfChannels",
                  str_cat(h.channels, " is not supported (only 1)"));
    if (!h.binary) throw_key(path, "BinaryData", "text voxel data is not supported");
    if (h.header_size < -1) throw_key(path, "HeaderSize", "must be -1 or more");
    if (h.compressed && h.header_size == -1)
        throw_key(path, "HeaderSize", "-1 is not supported for compressed data");
    if (lowercase(h.data_file) == "list" || h.data_file.find('%') != std::string::npos)
        throw_key(path, "ElementDataFile",
                  "data split over several files is not supported");
    MetaLayout layout;
    // A 2-D image is a volume of one slice.
    layout.dims[2] = 1;
    for (int a = 0; a < *h.ndims; ++a) layout.dims[a] = h.dim_size[a];
    layout.stored = *h.type;
    layout.type = converted_type(layout.stored);
    layout.order = h.msb ? ByteOrder::Big : ByteOrder::Little;
    layout.spacing = checked_spacing(h, path);
    layout.orientation = checked_orientation(h, path);
    return layout;
}

// The file holding the voxels and where in it they (or HeaderSize) start.
struct DataStart {
    std::string path;
    std::uint64_t file_size = 0;
    std::uint64_t offset = 0;
};

DataStart locate_data(const MetaHeader& h, const std::string& path, std::uint64_t size,
                      FileList* files) {
    if (lowercase(h.data_file) == "local") return {path, size, h.end_of_header};
    std::string data_path = path_beside(path, h.data_file);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(data_path, ec))
        throw Error(path, str_cat("data file '", data_path, "' does not exist"));
    DataStart start{data_path, file_size(data_path), 0};
    note_read(files, data_path);
    return start;
}

Volume read_uncompressed(const MetaHeader& h, const MetaLayout& layout,
                         const std::string& path, const DataStart& start,
                         const ReadOptions& options) {
    std::uint64_t bytes = stored_volume_bytes(path, layout.dims[0], layout.dims[1],
                                              layout.dims[2], layout.stored);
    std::uint64_t skip = locate_voxel_data(start.path, start.file_size - start.offset,
                                           h.header_size, bytes);
    Volume volume = allocate_volume(path, layout.dims[0], layout.dims[1], layout.dims[2],
                                    layout.type, options);
    std::ifstream in(start.path, std::ios::binary);
    in.seekg(std::streamoff(start.offset + skip));
    read_stored_voxels(in, start.path, volume, layout.stored, layout.order);
    return volume;
}

Volume read_compressed(const MetaHeader& h, const MetaLayout& layout,
                       const std::string& path, const DataStart& start,
                       const ReadOptions& options) {
    std::uint64_t bytes = stored_volume_bytes(path, layout.dims[0], layout.dims[1],
                                              layout.dims[2], layout.stored);
    auto skip = std::uint64_t(h.header_size);
    std::uint64_t available =
        start.file_size - std::min(start.file_size, start.offset + skip);
    std::uint64_t compressed = available;
    if (h.compressed_size) {
        if (*h.compressed_size <= 0 || std::uint64_t(*h.compressed_size) > available)
            throw Error(start.path,
                        str_cat("truncated: CompressedDataSize is ", *h.compressed_size,
                                ", the file holds ", available, " bytes of data"));
        compressed = std::uint64_t(*h.compressed_size);
    }
    if (bytes > max_inflated_size(compressed))
        throw Error(start.path,
                    str_cat("truncated: ", compressed,
                            " bytes of compressed data cannot hold the ", bytes,
                            " bytes of voxel data the header promises"));
    Volume volume = allocate_volume(path, layout.dims[0], layout.dims[1], layout.dims[2],
                                    layout.type, options);
    std::ifstream in(start.path, std::ios::binary);
    in.seekg(std::streamoff(start.offset + skip));
    if (layout.stored == stored_type_of(layout.type)) {
        inflate_exact(in, start.path, volume.bytes(), compressed);
        finish_voxels(volume, layout.order);
        return volume;
    }
    check_memory_budget(path, volume.byte_size() + bytes, options);
    std::vector<std::byte> stored(bytes);
    inflate_exact(in, start.path, stored, compressed);
    convert_voxels(stored, start.path, volume, layout.stored, layout.order);
    return volume;
}

// The name of the data file a detached header names: NAME.raw (.zraw) for NAME.mhd.
std::string detached_data_name(const std::string& path, const WriteOptions& options) {
    return std::filesystem::path(path).stem().string() +
           (options.gzip ? ".zraw" : ".raw");
}

std::string numbers_text(std::initializer_list<double> values) {
    std::string text;
    for (double v : values)
        text += str_cat(text.empty() ? "" : " ", exact_double_text(v));
    return text;
}

// TransformMatrix, Offset and AnatomicalOrientation, as ITK writes them; nothing for a
// volume without an orientation.
std::string orientation_text(const Volume& volume) {
    if (!volume.orientation()) return "";
    const Orientation& o = *volume.orientation();
    const std::array<Vec3d, 3>& a = o.axes;
    std::string code = o.patient ? opposite_letters(anatomical_code(a)) : "???";
    return str_cat("TransformMatrix = ",
                   numbers_text({a[0].x, a[0].y, a[0].z, a[1].x, a[1].y, a[1].z, a[2].x,
                                 a[2].y, a[2].z}),
                   "\n", "Offset = ", numbers_text({o.origin.x, o.origin.y, o.origin.z}),
                   "\n", "AnatomicalOrientation = ", code, "\n");
}

std::string header_text(const Volume& volume, const std::string& data_file,
                        std::optional<std::uint64_t> compressed_size) {
    Vec3i d = volume.dims();
    Vec3f s = volume.spacing();
    std::string text =
        str_cat("ObjectType = Image\n", "NDims = 3\n", "BinaryData = True\n",
                "BinaryDataByteOrderMSB = False\n",
                "CompressedData = ", compressed_size ? "True" : "False", "\n");
    if (compressed_size) text += str_cat("CompressedDataSize = ", *compressed_size, "\n");
    return text + orientation_text(volume) +
           str_cat("DimSize = ", d.x, " ", d.y, " ", d.z, "\n",
                   "ElementSpacing = ", exact_float_text(s.x), " ", exact_float_text(s.y),
                   " ", exact_float_text(s.z), "\n",
                   "ElementType = ", element_type_name(volume.type()), "\n",
                   "ElementDataFile = ", data_file, "\n");
}

}  // namespace

bool sniff_metaimage(std::span<const std::byte> head, std::uint64_t) {
    std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
    std::string_view first = text.substr(0, text.find('\n'));
    std::size_t equals = first.find('=');
    if (equals == first.npos) return false;
    std::string_view key = trim(first.substr(0, equals));
    return key == "ObjectType" || key == "NDims";
}

std::optional<RawSource> locate_metaimage(const std::string& path, const ReadOptions&) {
    std::uint64_t size = file_size(path);
    MetaHeader header = parse_header(path, size);
    MetaLayout layout = check_header(header, path);
    if (header.compressed || layout.stored != stored_type_of(layout.type))
        return std::nullopt;
    DataStart start = locate_data(header, path, size, nullptr);
    std::uint64_t bytes = checked_volume_bytes(path, layout.dims[0], layout.dims[1],
                                               layout.dims[2], layout.type);
    std::uint64_t skip = locate_voxel_data(start.path, start.file_size - start.offset,
                                           header.header_size, bytes);
    const Vec3i dims{int(layout.dims[0]), int(layout.dims[1]), int(layout.dims[2])};
    return RawSource{
        {start.path},
        {dims, layout.type, layout.order, start.offset + skip, layout.spacing},
        layout.orientation};
}

Volume read_metaimage(const std::string& path, const ReadOptions& options,
                      FileList* files) {
    note_read(files, path);
    std::uint64_t size = file_size(path);
    MetaHeader header = parse_header(path, size);
    MetaLayout layout = check_header(header, path);
    DataStart start = locate_data(header, path, size, files);
    Volume volume = header.compressed
                        ? read_compressed(header, layout, path, start, options)
                        : read_uncompressed(header, layout, path, start, options);
    volume.set_spacing(layout.spacing);
    volume.set_orientation(layout.orientation);
    return volume;
}

void write_metaimage(const Volume& volume, const std::string& path,
                     const WriteOptions& options) {
    // The header states the compressed size, so compressed voxels are made first.
    std::optional<std::string> compressed;
    if (options.gzip) {
        std::ostringstream buffer;
        write_deflated(buffer, Container::Zlib, [&](std::ostream& s) {
            write_voxels(s, volume, ByteOrder::Little);
        });
        compressed = std::move(buffer).str();
    }
    auto write_data = [&](std::ostream& out) {
        if (compressed)
            out.write(compressed->data(), std::streamsize(compressed->size()));
        else
            write_voxels(out, volume, ByteOrder::Little);
    };
    std::optional<std::uint64_t> compressed_size;
    if (compressed) compressed_size = compressed->size();
    if (!writes_format(path, options, ".mhd")) {
        AtomicFile file(path);
        file.stream() << header_text(volume, "LOCAL", compressed_size);
        write_data(file.stream());
        file.commit();
        return;
    }
    std::string data_name = detached_data_name(path, options);
    AtomicFile data(path_beside(path, data_name));
    write_data(data.stream());
    data.commit();
    AtomicFile header(path);
    header.stream() << header_text(volume, data_name, compressed_size);
    header.commit();
}

FileList metaimage_output_files(const std::string& path, const WriteOptions& options) {
    if (!writes_format(path, options, ".mhd")) return {path};
    return {path_beside(path, detached_data_name(path, options)), path};
}

}  // namespace volvis::io
