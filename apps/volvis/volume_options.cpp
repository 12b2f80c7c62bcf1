#include "volume_options.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "volvis/util/error.h"

namespace volvis::cli {

namespace {

template <typename T>
bool parse_whole(std::string_view text, T& value) {
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

std::vector<std::string_view> split(std::string_view text, char separator) {
    std::vector<std::string_view> parts;
    for (std::size_t at = 0;;) {
        std::size_t end = text.find(separator, at);
        parts.push_back(text.substr(at, end - at));
        if (end == std::string_view::npos) return parts;
        at = end + 1;
    }
}

// "XxYxZ", or "XxY" for a slice stack (z = 0: every slice found).
Vec3i parse_dims(std::string_view text, bool slice_stack) {
    std::vector<std::string_view> parts = split(text, 'x');
    std::string expected = slice_stack ? "XxY or XxYxZ" : "XxYxZ";
    auto bad = [&](std::string_view why) {
        return Error("--raw-dims",
                     str_cat("'", text, "' ", why, " (expected ", expected,
                             ", e.g. 256x256", slice_stack ? "" : "x113", ")"));
    };
    if (parts.size() != 3 && !(slice_stack && parts.size() == 2))
        throw bad("is malformed");
    Vec3i dims{0, 0, 0};
    for (std::size_t a = 0; a < parts.size(); ++a)
        if (!parse_whole(parts[a], dims[int(a)]) || dims[int(a)] <= 0)
            throw bad(str_cat("has '", parts[a], "', not a positive integer"));
    return dims;
}

Vec3f parse_spacing(std::string_view text) {
    std::vector<std::string_view> parts = split(text, ',');
    Vec3f spacing;
    bool ok = parts.size() == 3;
    for (int a = 0; ok && a < 3; ++a)
        ok = parse_whole(parts[std::size_t(a)], spacing[a]) &&
             std::isfinite(spacing[a]) && spacing[a] > 0.f;
    if (!ok)
        throw Error("--spacing",
                    str_cat("'", text, "' must be three positive numbers X,Y,Z"));
    return spacing;
}

// Runs parse(text), naming `option` in the message of the Error it throws.
template <typename Parse>
auto parse_option(std::string_view option, const std::string& text, Parse parse) {
    try {
        return parse(text);
    } catch (const Error& e) {
        throw Error(option, e.what());
    }
}

}  // namespace

std::uint64_t parse_byte_size(std::string_view option, std::string_view text) {
    std::uint64_t scale = 1;
    std::string_view number = text;
    if (!text.empty()) {
        switch (text.back()) {
            case 'K':
            case 'k':
                scale = std::uint64_t(1) << 10;
                break;
            case 'M':
            case 'm':
                scale = std::uint64_t(1) << 20;
                break;
            case 'G':
            case 'g':
                scale = std::uint64_t(1) << 30;
                break;
            case 'T':
            case 't':
                scale = std::uint64_t(1) << 40;
                break;
        }
        if (scale > 1) number.remove_suffix(1);
    }
    std::uint64_t value = 0;
    if (!parse_whole(number, value) || value == 0)
        throw Error(option,
                    str_cat("'", text, "' is not a positive size (e.g. 8G, 512M, 64K)"));
    if (value > std::numeric_limits<std::uint64_t>::max() / scale)
        throw Error(option, str_cat("'", text, "' is too large"));
    return value * scale;
}

void VolumeOptions::add_to(CLI::App& command) {
    raw_dims_option_ = command.add_option("--raw-dims", raw_dims_,
                                          "Read headerless data of these dimensions, "
                                          "XxYxZ (a slice stack: XxY, or XxYxZ for "
                                          "the first Z slices)");
    layout_options_ = {
        command.add_option(
            "--raw-type", raw_type_,
            "Voxel type of headerless data: uint8, uint16, int16, float32"),
        command.add_option("--byte-order", byte_order_,
                           "Byte order of headerless data: little (default) or big"),
        command.add_option("--header-bytes", header_bytes_,
                           "Bytes to skip at the start of a raw file (of each slice)"),
        command.add_option("--spacing", spacing_,
                           "Voxel spacing of headerless data, X,Y,Z (default 1,1,1)"),
        command.add_flag(
            "--slice-stack", slice_stack_,
            "The volume is a stack of numbered slice files NAME.1 ... NAME.N, ordered by "
            "number: name it by any one slice (CThead/CThead.1), by NAME (CThead/CThead) "
            "or "
            "by the folder that holds only that stack"),
    };
    command.add_option("--max-memory", max_memory_,
                       "Refuse volumes larger than this, e.g. 8G, 512M (default 8G)");
    command.add_option("--series", series_,
                       "DICOM: the Series Instance UID to read from a folder of several "
                       "series");
}

io::RawLayout VolumeOptions::raw_layout() const {
    if (raw_type_.empty()) throw Error("--raw-dims", "needs --raw-type as well");
    io::RawLayout layout;
    layout.dims = parse_dims(raw_dims_, slice_stack_);
    layout.type = parse_option("--raw-type", raw_type_, parse_voxel_type);
    layout.byte_order = parse_option("--byte-order", byte_order_, io::parse_byte_order);
    layout.header_bytes = header_bytes_;
    if (!spacing_.empty()) layout.spacing = parse_spacing(spacing_);
    return layout;
}

io::ReadOptions VolumeOptions::read_options() const {
    io::ReadOptions options;
    options.max_memory = parse_byte_size("--max-memory", max_memory_);
    options.series = series_;
    if (raw_dims_option_->count() == 0) {
        for (const CLI::Option* option : layout_options_)
            if (option->count() > 0)
                throw Error(option->get_name(),
                            "needs --raw-dims (it describes headerless data)");
        return options;
    }
    options.raw = raw_layout();
    options.slice_stack = slice_stack_;
    return options;
}

}  // namespace volvis::cli
