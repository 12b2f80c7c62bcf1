#include "volvis/io/header_fields.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

std::string read_header_text(const std::string& path, std::uint64_t file_size) {
    std::string text(std::min(file_size, kMaxHeaderBytes), '\0');
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    in.read(text.data(), std::streamsize(text.size()));
    text.resize(std::size_t(in.gcount()));
    return text;
}

std::string read_small_text_file(const std::string& path, std::uint64_t max_bytes,
                                 std::string_view what) {
    const std::uint64_t size = file_size(path);
    if (size > max_bytes)
        throw Error(path, str_cat(what, " of ", size, " bytes is too large"));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::optional<std::string_view> next_line(std::string_view text, std::size_t* pos) {
    std::size_t end = text.find('\n', *pos);
    if (end == std::string_view::npos) return std::nullopt;
    std::string_view line = text.substr(*pos, end - *pos);
    if (line.ends_with('\r')) line.remove_suffix(1);
    *pos = end + 1;
    return line;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

std::string lowercase(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return out;
}

std::vector<std::string_view> split_words(std::string_view s) {
    std::vector<std::string_view> words;
    for (std::size_t i = 0; i < s.size();) {
        while (i < s.size() && is_space(s[i])) ++i;
        std::size_t start = i;
        while (i < s.size() && !is_space(s[i])) ++i;
        if (i > start) words.push_back(s.substr(start, i - start));
    }
    return words;
}

std::optional<std::int64_t> parse_int(std::string_view s) {
    if (s.starts_with('+')) s.remove_prefix(1);
    std::int64_t value = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return value;
}

std::optional<double> parse_double(std::string_view s) {
    if (s.starts_with('+')) s.remove_prefix(1);
    double value = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return value;
}

std::string exact_float_text(float value) {
    std::array<char, 32> text{};
    auto result = std::to_chars(text.data(), text.data() + text.size(), value);
    return std::string(text.data(), result.ptr);
}

std::string exact_double_text(double value) {
    std::array<char, 32> text{};
    // + 0.0 turns a negative zero (a flipped axis's zero component) into "0".
    auto result = std::to_chars(text.data(), text.data() + text.size(), value + 0.0);
    return std::string(text.data(), result.ptr);
}

std::string quoted_excerpt(std::string_view s) {
    constexpr std::size_t kMaxShown = 40;
    std::string out = "'";
    for (std::size_t i = 0; i < std::min(s.size(), kMaxShown); ++i)
        out += std::isprint(static_cast<unsigned char>(s[i])) ? s[i] : '?';
    if (s.size() > kMaxShown) out += "...";
    return out + "'";
}

std::string path_beside(const std::string& header_path, std::string_view name) {
    std::filesystem::path file(name);
    if (file.is_absolute()) return file.string();
    return (std::filesystem::path(header_path).parent_path() / file).string();
}

std::int64_t int_value(const std::string& path, std::string_view what,
                       std::string_view value) {
    std::optional<std::int64_t> n = parse_int(value);
    if (!n)
        throw Error(path,
                    str_cat(what, ": ", quoted_excerpt(value), " is not an integer"));
    return *n;
}

std::vector<std::int64_t> int_values(const std::string& path, std::string_view what,
                                     std::string_view value) {
    std::vector<std::int64_t> list;
    for (std::string_view word : split_words(value))
        list.push_back(int_value(path, what, word));
    return list;
}

std::vector<double> double_values(const std::string& path, std::string_view what,
                                  std::string_view value) {
    std::vector<double> list;
    for (std::string_view word : split_words(value)) {
        std::optional<double> d = parse_double(word);
        if (!d)
            throw Error(path,
                        str_cat(what, ": ", quoted_excerpt(word), " is not a number"));
        list.push_back(*d);
    }
    return list;
}

}  // namespace volvis::io
