#include "volvis/io/read_options_text.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

#include "volvis/io/voxel_conversion.h"
#include "volvis/util/error.h"

namespace volvis::io {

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

ReadOptions parse_read_options(const ReadOptionsText& text) {
    ReadOptions options;
    options.max_memory = parse_byte_size("--max-memory", text.max_memory);
    options.series = text.series;
    const std::pair<const char*, int> picks[] = {{"--frame-group", text.frame_group},
                                                 {"--channel", text.channel},
                                                 {"--time", text.time}};
    for (auto [name, value] : picks)
        if (value < 0) throw Error(name, str_cat(value, " is not a number from 1 on"));
    options.frame_group = text.frame_group;
    options.channel = text.channel;
    options.time = text.time;
    if (!text.raw_dims) {
        const std::pair<const char*, bool> layout[] = {
            {"--raw-type", text.raw_type.has_value()},
            {"--byte-order", text.byte_order.has_value()},
            {"--header-bytes", text.header_bytes.has_value()},
            {"--spacing", text.spacing.has_value()},
            {"--slice-stack", text.slice_stack},
        };
        for (auto [name, given] : layout)
            if (given)
                throw Error(name, "needs --raw-dims (it describes headerless data)");
        return options;
    }
    if (!text.raw_type) throw Error("--raw-dims", "needs --raw-type as well");
    RawLayout layout;
    layout.dims = parse_dims(*text.raw_dims, text.slice_stack);
    StoredType stored = parse_option("--raw-type", *text.raw_type, parse_stored_type);
    layout.type = converted_type(stored);
    if (stored != stored_type_of(layout.type)) layout.stored = stored;
    layout.byte_order = parse_option("--byte-order", text.byte_order.value_or("little"),
                                     parse_byte_order);
    layout.header_bytes = text.header_bytes.value_or(0);
    if (text.spacing) layout.spacing = parse_spacing(*text.spacing);
    options.raw = layout;
    options.slice_stack = text.slice_stack;
    return options;
}

}  // namespace volvis::io
