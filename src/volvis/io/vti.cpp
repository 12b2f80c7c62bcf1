#include "volvis/io/vti.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <istream>
#include <map>
#include <optional>
#include <sstream>
#include <streambuf>
#include <vector>

#include "volvis/io/header_fields.h"
#include "volvis/io/voxel_conversion.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::size_t kWrittenBlockBytes = 32768;  // vtkZLibDataCompressor's default

// A start tag of the XML: its name, attributes and where it lies in the text. The few
// elements of a .vti are found by name; its appended data is not XML at all, so no XML
// parser would read the file.
struct XmlTag {
    std::map<std::string, std::string, std::less<>> attributes;
    std::size_t begin = 0;  // at '<'
    std::size_t end = 0;    // just after '>'
    bool self_closing = false;

    std::optional<std::string_view> attribute(std::string_view name) const {
        auto it = attributes.find(name);
        if (it == attributes.end()) return std::nullopt;
        return it->second;
    }
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The first start tag <NAME ...> at or after `from` and before `until`, or nullopt.
std::optional<XmlTag> find_tag(const std::string& path, std::string_view text,
                               std::string_view name, std::size_t from,
                               std::size_t until = std::string_view::npos) {
    const std::string open = str_cat("<", name);
    for (std::size_t at = text.find(open, from); at < until && at != text.npos;
         at = text.find(open, at + 1)) {
        std::size_t i = at + open.size();
        if (i < text.size() && !is_space(text[i]) && text[i] != '>' && text[i] != '/')
            continue;  // a longer name: <PointDataX
        XmlTag tag;
        tag.begin = at;
        while (true) {
            while (i < text.size() && is_space(text[i])) ++i;
            if (i >= text.size())
                throw Error(path, str_cat("truncated XML: <", name, "> does not end"));
            if (text[i] == '>' || text.substr(i, 2) == "/>") {
                tag.self_closing = text[i] == '/';
                tag.end = i + (tag.self_closing ? 2 : 1);
                return tag;
            }
            std::size_t equals = text.find('=', i);
            if (equals == text.npos || equals + 1 >= text.size() ||
                (text[equals + 1] != '"' && text[equals + 1] != '\''))
                throw Error(path, str_cat("malformed attribute in <", name, ">"));
            std::string key(trim(text.substr(i, equals - i)));
            std::size_t close = text.find(text[equals + 1], equals + 2);
            if (close == text.npos)
                throw Error(path, str_cat("truncated XML: <", name, "> does not end"));
            tag.attributes[key] =
                std::string(text.substr(equals + 2, close - equals - 2));
            i = close + 1;
        }
    }
    return std::nullopt;
}

XmlTag required_tag(const std::string& path, std::string_view text, std::string_view name,
                    std::size_t from, std::size_t until = std::string_view::npos) {
    std::optional<XmlTag> tag = find_tag(path, text, name, from, until);
    if (!tag) throw Error(path, str_cat("no <", name, "> element"));
    return *tag;
}

std::vector<double> numbers(const std::string& path, const XmlTag& tag,
                            std::string_view name, std::size_t count) {
    std::string_view value = *tag.attribute(name);
    std::vector<double> values = double_values(path, name, value);
    if (values.size() != count)
        throw Error(path, str_cat(name, " ", quoted_excerpt(value), " must be ", count,
                                  " numbers"));
    return values;
}

std::vector<std::int64_t> extent_of(const std::string& path, const XmlTag& tag,
                                    std::string_view name) {
    std::optional<std::string_view> value = tag.attribute(name);
    if (!value) throw Error(path, str_cat("no ", name, " attribute"));
    std::vector<std::int64_t> extent = int_values(path, name, *value);
    if (extent.size() != 6)
        throw Error(path,
                    str_cat(name, " ", quoted_excerpt(*value), " must be 6 integers"));
    // Within 32 bits, so that the dimensions (their differences) cannot overflow.
    for (std::int64_t e : extent)
        if (e < INT32_MIN || e > INT32_MAX)
            throw Error(path, str_cat(name, " ", quoted_excerpt(*value),
                                      " must lie within 32-bit integers"));
    return extent;
}

struct TypeName {
    std::string_view name;
    StoredType type;
};

constexpr TypeName kTypeNames[] = {
    {"Int8", StoredType::Int8},       {"UInt8", StoredType::UInt8},
    {"Int16", StoredType::Int16},     {"UInt16", StoredType::UInt16},
    {"Int32", StoredType::Int32},     {"UInt32", StoredType::UInt32},
    {"Int64", StoredType::Int64},     {"UInt64", StoredType::UInt64},
    {"Float32", StoredType::Float32}, {"Float64", StoredType::Float64},
};

StoredType parse_type(const std::string& path, std::string_view name) {
    for (const TypeName& t : kTypeNames)
        if (t.name == name) return t.type;
    throw Error(path, str_cat("DataArray type ", quoted_excerpt(name),
                              " is not read (Int8 to UInt64, Float32, Float64)"));
}

std::string_view type_name(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return "UInt8";
        case VoxelType::UInt16:
            return "UInt16";
        case VoxelType::Int16:
            return "Int16";
        case VoxelType::Float32:
            break;
    }
    return "Float32";
}

// The bytes of base64 text, white space ignored. A quartet padded with '=' may be
// followed by more: VTK encodes the header of a data array apart from its data.
std::vector<std::byte> decode_base64(const std::string& path, std::string_view text) {
    auto value_of = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<std::byte> out;
    out.reserve(text.size() / 4 * 3);
    int quartet[4];
    int held = 0, padding = 0;
    for (char c : text) {
        if (is_space(c)) continue;
        if (c == '=' && held >= 2) {
            quartet[held++] = 0;
            ++padding;
        } else {
            int v = value_of(c);
            if (v < 0 || padding > 0) throw Error(path, "binary data is not base64");
            quartet[held++] = v;
        }
        if (held < 4) continue;
        std::uint32_t bits = std::uint32_t(quartet[0]) << 18 |
                             std::uint32_t(quartet[1]) << 12 |
                             std::uint32_t(quartet[2]) << 6 | std::uint32_t(quartet[3]);
        for (int i = 0; i < 3 - padding; ++i)
            out.push_back(std::byte(bits >> (16 - 8 * i)));
        held = padding = 0;
    }
    if (held != 0) throw Error(path, "truncated base64 data");
    return out;
}

// An input stream over bytes in memory: decoded base64.
class MemoryBuffer : public std::streambuf {
  public:
    explicit MemoryBuffer(std::span<std::byte> bytes) {
        char* begin = reinterpret_cast<char*>(bytes.data());
        setg(begin, begin, begin + bytes.size());
    }
};

struct Encoding {
    ByteOrder order = ByteOrder::Little;
    std::size_t header_word = 4;  // UInt32 or UInt64
    bool zlib = false;
    StoredType type = StoredType::UInt8;
};

// Reads the binary data of one array (its header and data) from `in`, which holds at
// most `available` bytes from where it stands, into `volume`.
void read_binary(std::istream& in, std::uint64_t available, const std::string& path,
                 const Encoding& e, const ReadOptions& options, Volume& volume) {
    auto word = [&]() -> std::uint64_t {
        std::uint64_t value = 0;
        if (!in.read(reinterpret_cast<char*>(&value), std::streamsize(e.header_word)))
            throw Error(path, "truncated: binary data ends inside its header");
        std::span<std::byte> bytes = std::as_writable_bytes(std::span(&value, 1));
        to_native_order(bytes.first(e.header_word), e.header_word, e.order);
        if (e.header_word == 4) {  // the low half, wherever the machine keeps it
            std::uint32_t low;
            std::memcpy(&low, &value, 4);
            value = low;
        }
        return value;
    };
    const std::uint64_t expected = volume.voxel_count() * stored_size(e.type);
    if (!e.zlib) {
        std::uint64_t bytes = word();
        if (bytes != expected)
            throw Error(path, str_cat("DataArray holds ", bytes,
                                      " bytes, its extent needs ", expected));
        read_stored_voxels(in, path, volume, e.type, e.order);
        return;
    }
    std::uint64_t blocks = word(), block_size = word(), last_size = word();
    if (blocks > available / e.header_word)
        throw Error(path, str_cat("truncated: ", blocks,
                                  " compressed blocks cannot fit in the file"));
    if (blocks == 0 || block_size == 0 || last_size > block_size ||
        blocks - 1 > expected / block_size ||
        (blocks - 1) * block_size + (last_size ? last_size : block_size) != expected)
        throw Error(path, str_cat("compressed blocks (", blocks, " of ", block_size,
                                  " bytes, the last ", last_size, ") do not hold the ",
                                  expected, " bytes its extent needs"));
    const std::uint64_t after_table =
        available - std::min(available, (3 + blocks) * e.header_word);
    std::vector<std::uint64_t> compressed(blocks);
    std::uint64_t total = 0;
    for (std::uint64_t& size : compressed) {
        size = word();
        total += std::min(size, available);  // no sum of sizes that fit can overflow
        if (total > after_table)
            throw Error(path, str_cat("truncated: compressed blocks of ", total,
                                      " bytes or more, the file holds ", after_table));
    }
    // Types that are converted are inflated beside the volume.
    const bool converted = e.type != stored_type_of(volume.type());
    if (converted) check_memory_budget(path, expected + volume.byte_size(), options);
    std::vector<std::byte> stored_copy(converted ? expected : 0);
    std::span<std::byte> stored = converted ? std::span(stored_copy) : volume.bytes();
    std::vector<Bytef> block;
    for (std::uint64_t i = 0; i < blocks; ++i) {
        block.resize(compressed[i]);
        if (!in.read(reinterpret_cast<char*>(block.data()),
                     std::streamsize(block.size())))
            throw Error(path, str_cat("truncated: compressed block ", i + 1, " of ",
                                      blocks, " ends early"));
        std::uint64_t size = i + 1 == blocks && last_size ? last_size : block_size;
        auto length = uLongf(size);
        int status = uncompress(reinterpret_cast<Bytef*>(stored.data() + i * block_size),
                                &length, block.data(), uLong(block.size()));
        if (status != Z_OK || length != size)
            throw Error(path, str_cat("compressed block ", i + 1, " of ", blocks,
                                      status == Z_BUF_ERROR && length == size
                                          ? " expands beyond its size"
                                          : " is corrupt or short"));
    }
    if (!converted) return finish_voxels(volume, e.order);
    convert_voxels(stored, path, volume, e.type, e.order);
}

// The text of `path` from byte `from` to its end.
std::string file_text_from(const std::string& path, std::uint64_t from,
                           std::uint64_t size) {
    std::string text(size - std::min(size, from), '\0');
    std::ifstream in(path, std::ios::binary);
    in.seekg(std::streamoff(from));
    if (!in.read(text.data(), std::streamsize(text.size())))
        throw Error(path, "cannot read");
    return text;
}

}  // namespace

bool sniff_vti(std::span<const std::byte> head, std::uint64_t) {
    std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
    std::size_t at = text.find("<VTKFile");
    return text.starts_with("<") && at != text.npos &&
           text.find("ImageData", at) != text.npos;
}

Volume read_vti(const std::string& path, const ReadOptions& options, FileList* files) {
    note_read(files, path);
    const std::uint64_t size = file_size(path);
    std::string text = read_header_text(path, size);
    XmlTag file_tag = required_tag(path, text, "VTKFile", 0);
    std::string_view kind = file_tag.attribute("type").value_or("");
    if (kind != "ImageData")
        throw Error(path, str_cat("VTKFile type ", quoted_excerpt(kind),
                                  " is not read (only ImageData)"));
    Encoding e;
    std::string_view order = file_tag.attribute("byte_order").value_or("LittleEndian");
    if (order != "LittleEndian" && order != "BigEndian")
        throw Error(path, str_cat("byte_order ", quoted_excerpt(order),
                                  " must be LittleEndian or BigEndian"));
    e.order = order == "BigEndian" ? ByteOrder::Big : ByteOrder::Little;
    std::string_view header = file_tag.attribute("header_type").value_or("UInt32");
    if (header != "UInt32" && header != "UInt64")
        throw Error(path, str_cat("header_type ", quoted_excerpt(header),
                                  " must be UInt32 or UInt64"));
    e.header_word = header == "UInt64" ? 8 : 4;
    std::string_view compressor = file_tag.attribute("compressor").value_or("");
    if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
        throw Error(path, str_cat("compressor ", quoted_excerpt(compressor),
                                  " is not read (only vtkZLibDataCompressor)"));
    e.zlib = !compressor.empty();

    XmlTag image = required_tag(path, text, "ImageData", file_tag.end);
    std::vector<std::int64_t> extent = extent_of(path, image, "WholeExtent");
    Vec3f spacing{1.f, 1.f, 1.f};
    if (image.attribute("Spacing")) {
        std::vector<double> s = numbers(path, image, "Spacing", 3);
        if (!std::all_of(s.begin(), s.end(), [](double v) {
                return std::isfinite(v) && float(std::abs(v)) > 0.f;
            }))
            throw Error(path,
                        str_cat("Spacing ", quoted_excerpt(*image.attribute("Spacing")),
                                " must be nonzero"));
        spacing = {float(std::abs(s[0])), float(std::abs(s[1])), float(std::abs(s[2]))};
    }
    if (image.attribute("Origin")) numbers(path, image, "Origin", 3);
    if (image.attribute("Direction")) numbers(path, image, "Direction", 9);

    XmlTag piece = required_tag(path, text, "Piece", image.end);
    if (find_tag(path, text, "Piece", piece.end))
        throw Error(path, "holds more than one Piece; only one is read");
    if (extent_of(path, piece, "Extent") != extent)
        throw Error(path, "the Piece's Extent is not the WholeExtent");
    std::optional<XmlTag> point_data = find_tag(path, text, "PointData", piece.end);
    std::size_t point_data_end = point_data && !point_data->self_closing
                                     ? text.find("</PointData>", point_data->end)
                                     : std::string::npos;
    std::optional<XmlTag> array;
    if (point_data_end != std::string::npos) {
        std::optional<std::string_view> scalars = point_data->attribute("Scalars");
        for (std::optional<XmlTag> a =
                 find_tag(path, text, "DataArray", point_data->end, point_data_end);
             a; a = find_tag(path, text, "DataArray", a->end, point_data_end)) {
            if (!array) array = a;
            if (scalars && a->attribute("Name") == scalars) {
                array = a;
                break;
            }
        }
    }
    if (!array) throw Error(path, "no DataArray in the PointData of the Piece");
    e.type = parse_type(path, array->attribute("type").value_or(""));
    if (array->attribute("NumberOfComponents").value_or("1") != "1")
        throw Error(path, str_cat("DataArray of ",
                                  quoted_excerpt(*array->attribute("NumberOfComponents")),
                                  " components is not read (only 1)"));
    std::string_view format = array->attribute("format").value_or("");

    std::int64_t d[3];
    for (int axis = 0; axis < 3; ++axis)
        d[axis] = extent[2 * axis + 1] - extent[2 * axis] + 1;
    Volume volume =
        allocate_volume(path, d[0], d[1], d[2], converted_type(e.type), options);

    if (format == "appended") {
        XmlTag appended = required_tag(path, text, "AppendedData", array->end);
        std::size_t underscore = appended.end;
        while (underscore < text.size() && is_space(text[underscore])) ++underscore;
        if (underscore >= text.size() || text[underscore] != '_')
            throw Error(path, "AppendedData does not start with '_'");
        std::int64_t offset =
            int_value(path, "offset", array->attribute("offset").value_or(""));
        std::uint64_t start =
            underscore + 1 + std::uint64_t(std::max<std::int64_t>(offset, 0));
        if (offset < 0 || start > size)
            throw Error(path, str_cat("offset ", offset, " lies beyond the file"));
        std::string_view encoding = appended.attribute("encoding").value_or("");
        if (encoding == "raw") {
            std::ifstream in(path, std::ios::binary);
            in.seekg(std::streamoff(start));
            read_binary(in, size - start, path, e, options, volume);
        } else if (encoding == "base64") {
            std::string rest = file_text_from(path, start, size);
            std::vector<std::byte> bytes =
                decode_base64(path, std::string_view(rest).substr(0, rest.find('<')));
            MemoryBuffer buffer(bytes);
            std::istream in(&buffer);
            read_binary(in, bytes.size(), path, e, options, volume);
        } else {
            throw Error(path, str_cat("AppendedData encoding ", quoted_excerpt(encoding),
                                      " must be raw or base64"));
        }
    } else if (format == "binary" || format == "ascii") {
        if (array->self_closing) throw Error(path, "inline DataArray holds no data");
        std::size_t close = text.find("</DataArray>", array->end);
        if (close == std::string::npos && text.size() < size) {
            text += file_text_from(path, text.size(), size);
            close = text.find("</DataArray>", array->end);
        }
        if (close == std::string::npos)
            throw Error(path, "truncated XML: <DataArray> has no end");
        std::string_view content =
            std::string_view(text).substr(array->end, close - array->end);
        if (format == "ascii") {
            std::istringstream in{std::string(content)};
            read_text_voxels(in, path, volume, e.type);
        } else {
            std::vector<std::byte> bytes = decode_base64(path, content);
            MemoryBuffer buffer(bytes);
            std::istream in(&buffer);
            read_binary(in, bytes.size(), path, e, options, volume);
        }
    } else {
        throw Error(path, str_cat("DataArray format ", quoted_excerpt(format),
                                  " must be ascii, binary or appended"));
    }
    volume.set_spacing(spacing);
    return volume;
}

void write_vti(const Volume& volume, const std::string& path,
               const WriteOptions& options) {
    const Vec3i d = volume.dims();
    const Vec3f s = volume.spacing();
    const std::string extent = str_cat("0 ", d.x - 1, " 0 ", d.y - 1, " 0 ", d.z - 1);
    AtomicFile file(path);
    std::ostream& out = file.stream();
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
           "byte_order=\"LittleEndian\" header_type=\"UInt64\""
        << (options.gzip ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n"
        << "  <ImageData WholeExtent=\"" << extent << "\" Origin=\"0 0 0\" Spacing=\""
        << exact_float_text(s.x) << " " << exact_float_text(s.y) << " "
        << exact_float_text(s.z) << "\" Direction=\"1 0 0 0 1 0 0 0 1\">\n"
        << "    <Piece Extent=\"" << extent << "\">\n"
        << "      <PointData Scalars=\"scalars\">\n"
        << "        <DataArray type=\"" << type_name(volume.type())
        << "\" Name=\"scalars\" format=\"appended\" offset=\"0\"/>\n"
        << "      </PointData>\n    </Piece>\n  </ImageData>\n"
        << "  <AppendedData encoding=\"raw\">\n   _";
    auto put_word = [&](std::uint64_t value) {
        std::byte bytes[8];
        std::memcpy(bytes, &value, 8);
        to_native_order(bytes, 8,
                        ByteOrder::Little);  // native to little: its own inverse
        out.write(reinterpret_cast<const char*>(bytes), 8);
    };
    if (!options.gzip) {
        put_word(volume.byte_size());
        write_voxels(out, volume, ByteOrder::Little);
    } else {
        // The header lists each block's compressed size, so the blocks are made first.
        std::span<const std::byte> bytes = volume.bytes();
        std::vector<std::vector<Bytef>> blocks;
        std::vector<std::byte> plain;
        for (std::size_t at = 0; at < bytes.size(); at += kWrittenBlockBytes) {
            std::size_t n = std::min(kWrittenBlockBytes, bytes.size() - at);
            plain.assign(bytes.begin() + at, bytes.begin() + at + n);
            to_native_order(plain, volume.type(), ByteOrder::Little);
            uLongf length = compressBound(uLong(n));
            std::vector<Bytef>& block = blocks.emplace_back(length);
            if (compress2(block.data(), &length,
                          reinterpret_cast<const Bytef*>(plain.data()), uLong(n),
                          Z_DEFAULT_COMPRESSION) != Z_OK)
                throw Error(path, "zlib compression failed");
            block.resize(length);
        }
        put_word(blocks.size());
        put_word(kWrittenBlockBytes);
        put_word(bytes.size() % kWrittenBlockBytes);
        for (const std::vector<Bytef>& block : blocks) put_word(block.size());
        for (const std::vector<Bytef>& block : blocks)
            out.write(reinterpret_cast<const char*>(block.data()),
                      std::streamsize(block.size()));
    }
    out << "\n  </AppendedData>\n</VTKFile>\n";
    file.commit();
}

FileList vti_output_files(const std::string& path, const WriteOptions&) { return {path}; }

}  // namespace volvis::io
