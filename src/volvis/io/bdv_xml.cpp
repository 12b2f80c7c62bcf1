#include "volvis/io/bdv_xml.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <regex>

#include "volvis/io/hdf5.h"
#include "volvis/io/header_fields.h"
#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace fs = std::filesystem;

namespace {

// A project of thousands of views has an XML of a few MiB; larger is not one.
constexpr std::uint64_t kMaxXmlBytes = std::uint64_t(64) << 20;

struct DocumentDeleter {
    void operator()(xmlDoc* doc) const { xmlFreeDoc(doc); }
};
struct ContextDeleter {
    void operator()(xmlParserCtxt* context) const { xmlFreeParserCtxt(context); }
};

bool named(const xmlNode* node, const char* name) {
    return node->type == XML_ELEMENT_NODE &&
           std::strcmp(reinterpret_cast<const char*>(node->name), name) == 0;
}

// The first child element of `parent` called `name`, or null.
const xmlNode* child(const xmlNode* parent, const char* name) {
    if (!parent) return nullptr;
    for (const xmlNode* c = parent->children; c; c = c->next)
        if (named(c, name)) return c;
    return nullptr;
}

// The text an element holds, trimmed.
std::string text_of(const xmlNode* node) {
    std::unique_ptr<xmlChar, decltype(xmlFree)> text(xmlNodeGetContent(node), xmlFree);
    return text ? std::string(trim(reinterpret_cast<const char*>(text.get()))) : "";
}

std::string attribute(const xmlNode* node, const char* name) {
    std::unique_ptr<xmlChar, decltype(xmlFree)> value(
        xmlGetProp(node, reinterpret_cast<const xmlChar*>(name)), xmlFree);
    return value ? reinterpret_cast<const char*>(value.get()) : "";
}

// A path element (<BasePath>, <hdf5>): relative to `base` when its type is "relative",
// as BigDataViewer reads it, else as written.
fs::path path_of(const xmlNode* node, const fs::path& base) {
    fs::path written = text_of(node);
    return attribute(node, "type") == "relative" ? base / written : written;
}

BdvSetup parse_setup(const xmlNode* node, const std::string& path) {
    BdvSetup setup;
    const xmlNode* id = child(node, "id");
    if (!id) throw Error(path, "a <ViewSetup> has no <id>");
    std::int64_t value = int_value(path, "ViewSetup id", text_of(id));
    if (value < 0 || value > 99)  // the .h5 names setups s00 to s99
        throw Error(path, str_cat("ViewSetup id ", value, " is not 0 to 99"));
    setup.id = int(value);
    const xmlNode* size = child(child(node, "voxelSize"), "size");
    if (!size) return setup;
    std::vector<double> numbers = double_values(path, "voxelSize size", text_of(size));
    if (numbers.size() != 3)
        throw Error(path, str_cat("voxelSize size has ", numbers.size(),
                                  " numbers, not 3 (x y z)"));
    Vec3f voxel_size;
    for (int i = 0; i < 3; ++i) {
        voxel_size[i] = float(numbers[std::size_t(i)]);
        if (!(voxel_size[i] > 0) || !std::isfinite(voxel_size[i]))
            throw Error(path, str_cat("voxelSize size ", numbers[std::size_t(i)],
                                      " is not a positive number"));
    }
    setup.voxel_size = voxel_size;
    return setup;
}

}  // namespace

BdvXml parse_bdv_xml(std::string_view text, const std::string& path) {
    if (text.size() > kMaxXmlBytes)
        throw Error(path, str_cat("an XML of ", text.size(), " bytes is too large"));
    // Once, before any parsing, as libxml2 asks of programs with threads.
    static const bool initialised = (xmlInitParser(), true);
    (void)initialised;
    std::unique_ptr<xmlParserCtxt, ContextDeleter> context(xmlNewParserCtxt());
    if (!context) throw Error(path, "out of memory");
    // No network, no entities substituted, no DTD loaded, no messages on stderr.
    std::unique_ptr<xmlDoc, DocumentDeleter> doc(
        xmlCtxtReadMemory(context.get(), text.data(), int(text.size()), nullptr, nullptr,
                          XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING));
    if (!doc) {
        const xmlError* e = xmlCtxtGetLastError(context.get());
        if (!e || !e->message) throw Error(path, "malformed XML");
        throw Error(path, str_cat("malformed XML at line ", e->line, ": ",
                                  quoted_excerpt(trim(e->message))));
    }
    const xmlNode* root = xmlDocGetRootElement(doc.get());
    if (!root || !named(root, "SpimData"))
        throw Error(path, "is XML, but not BigDataViewer's (no <SpimData>)");
    const xmlNode* sequence = child(root, "SequenceDescription");
    const xmlNode* loader = child(sequence, "ImageLoader");
    if (!loader) throw Error(path, "has no <SequenceDescription><ImageLoader>");
    if (std::string format = attribute(loader, "format"); format != "bdv.hdf5")
        throw Error(path, str_cat("image loader ", quoted_excerpt(format),
                                  " is not read (read: bdv.hdf5)"));
    const xmlNode* hdf5 = child(loader, "hdf5");
    if (!hdf5 || text_of(hdf5).empty())
        throw Error(path, "the bdv.hdf5 image loader names no <hdf5> file");

    fs::path folder = fs::path(path).parent_path();
    const xmlNode* base_path = child(root, "BasePath");
    fs::path base = base_path ? path_of(base_path, folder) : folder;
    BdvXml xml;
    xml.hdf5_file = path_of(hdf5, base).lexically_normal().string();
    for (const xmlNode* s = child(child(sequence, "ViewSetups"), "ViewSetup"); s;
         s = s->next)
        if (named(s, "ViewSetup")) xml.setups.push_back(parse_setup(s, path));
    if (xml.setups.empty())
        throw Error(path, "has no <SequenceDescription><ViewSetups><ViewSetup>");
    return xml;
}

BdvXml read_bdv_xml_file(const std::string& path, FileList* files) {
    const std::string text = read_small_text_file(path, kMaxXmlBytes, "an XML");
    note_read(files, path);
    return parse_bdv_xml(text, path);
}

std::optional<BdvXml> companion_bdv_xml(const std::string& hdf5_file, FileList* files) {
    fs::path xml_path = fs::path(hdf5_file).replace_extension(".xml");
    std::error_code ec;
    if (xml_path == fs::path(hdf5_file) || !fs::is_regular_file(xml_path, ec))
        return std::nullopt;
    BdvXml xml = read_bdv_xml_file(xml_path.string(), files);
    if (!fs::equivalent(xml.hdf5_file, hdf5_file, ec)) return std::nullopt;
    return xml;
}

std::optional<int> bdv_full_resolution_setup(const std::string& dataset) {
    static const std::regex level_zero(R"(/t\d{5}/s(\d{2})/0/cells)");
    std::smatch match;
    if (!std::regex_match(dataset, match, level_zero)) return std::nullopt;
    return std::stoi(match[1].str());
}

std::optional<Vec3f> bdv_voxel_size(const BdvXml& xml, int setup) {
    for (const BdvSetup& s : xml.setups)
        if (s.id == setup) return s.voxel_size;
    return std::nullopt;
}

bool sniff_bdv_xml(std::span<const std::byte> head, std::uint64_t) {
    std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
    return text.find("<SpimData") != std::string_view::npos;
}

Volume read_bdv_xml(const std::string& path, const ReadOptions& options,
                    FileList* files) {
    BdvXml xml = read_bdv_xml_file(path, files);
    const BdvSetup& first = xml.setups.front();
    std::error_code ec;
    if (!fs::is_regular_file(xml.hdf5_file, ec))
        throw Error(path, str_cat("the HDF5 file it names, ",
                                  quoted_excerpt(xml.hdf5_file), ", does not exist"));
    char dataset[32];
    std::snprintf(dataset, sizeof dataset, "/t00000/s%02d/0/cells", first.id);
    Volume volume = read_hdf5(str_cat(xml.hdf5_file, ":", dataset), options, files);
    if (first.voxel_size) volume.set_spacing(*first.voxel_size);
    return volume;
}

}  // namespace volvis::io
