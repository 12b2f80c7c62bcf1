// libFuzzer target for what the HDF5 reader's first child process makes of what the
// library tells it (io/hdf5_layout.h), in-process, in the child's order: the dataset a
// file given without one opens, its shape, its element type, an Imaris file's image, and
// the reply that the child writes of it. The input is what the library would say, a line
// each (the seeds were made from files that h5py wrote):
//
//   dataset NAME          a dataset of the file (as many as it has)
//   named NAME            the dataset the path names (none: the file's default)
//   shape N N N ...       the dataset's dimensions, slowest first (at most 32)
//   type CLASS SIZE SIGN  integer|float|other, bytes, signed|unsigned
//   ATTRIBUTE TEXT        ImageSizeX..Z, ExtMin0..2, ExtMax0..2: an Imaris attribute's text
//
// Each step may refuse with a one-line Error naming the file. A dataset that passes the
// child's last check must come back whole from its reply.
#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "one_line_error.h"
#include "volvis/io/hdf5_layout.h"
#include "volvis/io/hdf5_reply.h"

namespace {

using namespace volvis::io;

const std::string kPath = "input.h5";

// The input's lines: the first word of each, and the rest after one space.
std::multimap<std::string, std::string> parse_lines(std::string_view text) {
    std::multimap<std::string, std::string> lines;
    for (std::size_t start = 0; start < text.size();) {
        std::size_t end = std::min(text.find('\n', start), text.size());
        std::string_view line = text.substr(start, end - start);
        std::size_t space = std::min(line.find(' '), line.size());
        lines.emplace(line.substr(0, space),
                      line.substr(std::min(space + 1, line.size())));
        start = end + 1;
    }
    return lines;
}

// The words of `text` that are numbers, in order.
std::vector<hsize_t> numbers(std::string_view text) {
    std::vector<hsize_t> values;
    for (std::size_t start = 0; start < text.size() && values.size() < H5S_MAX_RANK;) {
        std::size_t end = std::min(text.find(' ', start), text.size());
        hsize_t value = 0;
        if (std::from_chars(text.data() + start, text.data() + end, value).ec ==
            std::errc())
            values.push_back(value);
        start = end + 1;
    }
    return values;
}

// The Imaris attribute `name`, read as the child reads it.
std::optional<double> attribute(const std::multimap<std::string, std::string>& lines,
                                const std::string& name) {
    auto found = lines.find(name);
    if (found == lines.end()) return std::nullopt;
    return parse_imaris_number(found->second);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto lines =
        parse_lines(std::string_view(reinterpret_cast<const char*>(data), size));
    auto value = [&](const std::string& key) {
        auto found = lines.find(key);
        return found == lines.end() ? std::string() : found->second;
    };

    std::string name = value("named");
    if (name.empty()) {
        std::vector<std::string> datasets;
        for (auto [it, end] = lines.equal_range("dataset"); it != end; ++it)
            datasets.push_back(it->second);
        if (!volvis::fuzz::runs_or_refuses(
                kPath, [&] { name = default_hdf5_dataset(kPath, datasets); }))
            return 0;
    }
    const std::vector<hsize_t> shape = numbers(value("shape"));
    const std::string type = value("type");
    const std::string type_class = type.substr(0, type.find(' '));
    const std::vector<hsize_t> type_size = numbers(type);
    Hdf5Dataset dataset;
    if (!volvis::fuzz::runs_or_refuses(kPath, [&] {
            check_hdf5_shape(kPath, name, shape);
            dataset = hdf5_dataset(
                name, shape,
                hdf5_stored_type(kPath,
                                 type_class == "integer" ? H5T_INTEGER
                                 : type_class == "float" ? H5T_FLOAT
                                                         : H5T_STRING,
                                 type_size.empty() ? 0 : std::size_t(type_size[0]),
                                 type.ends_with(" unsigned") ? H5T_SGN_NONE : H5T_SGN_2));
        }))
        return 0;
    if (name == std::string(kImarisChannel) + "/Data") {
        ImarisImage image;
        for (int axis = 0; axis < 3; ++axis) {
            image.size[axis] =
                attribute(lines, std::string("ImageSize") + char('X' + axis));
            image.extent_min[axis] = attribute(lines, "ExtMin" + std::to_string(axis));
            image.extent_max[axis] = attribute(lines, "ExtMax" + std::to_string(axis));
        }
        apply_imaris_image(image, dataset);
    }
    if (!volvis::fuzz::runs_or_refuses(kPath,
                                       [&] { check_hdf5_dataset(kPath, dataset); }))
        return 0;
    std::vector<std::byte> reply(kHdf5ReplyBytes);
    encode_hdf5_dataset(dataset, reply);
    if (decode_hdf5_dataset(kPath, reply) != dataset) std::abort();
    return 0;
}
