#include "volvis/io/header_text.h"

#include <algorithm>
#include <optional>

#include "volvis/util/error.h"

namespace volvis::io {

namespace {

template <typename T, typename Parse>
std::vector<T> parse_values(const std::string& path, std::string_view key,
                            std::string_view text, std::size_t count,
                            std::string_view what, Parse parse) {
    std::vector<std::string_view> words = split_words(text);
    std::string expected =
        count == 1 ? str_cat("one ", what) : str_cat(count, " ", what, "s");
    auto bad = [&] {
        return Error(
            path, str_cat(key, " ", quoted_excerpt(trim(text)), " must be ", expected));
    };
    if (words.size() != count) throw bad();
    std::vector<T> values;
    for (std::string_view word : words) {
        std::optional<T> value = parse(word);
        if (!value) throw bad();
        values.push_back(*value);
    }
    return values;
}

}  // namespace

std::vector<std::string_view> split_lines(std::string_view text) {
    std::vector<std::string_view> lines;
    std::size_t at = 0;
    while (std::optional<std::string_view> line = next_line(text, &at))
        lines.push_back(*line);
    if (at < text.size()) lines.push_back(text.substr(at));
    return lines;
}

KeyValues parse_key_values(std::string_view text, char separator) {
    KeyValues values;
    for (std::string_view line : split_lines(text)) {
        line = line.substr(0, line.find('#'));
        std::size_t at = line.find(separator);
        if (at == std::string_view::npos) continue;
        values[lowercase(trim(line.substr(0, at)))] =
            std::string(trim(line.substr(at + 1)));
    }
    return values;
}

const std::string& required_value(const KeyValues& values, const std::string& path,
                                  std::string_view key, char separator) {
    auto it = values.find(lowercase(key));
    if (it == values.end())
        throw Error(path, str_cat("header has no '", key, separator, "' line"));
    return it->second;
}

std::vector<std::int64_t> parse_integers(const std::string& path, std::string_view key,
                                         std::string_view text, std::size_t count) {
    return parse_values<std::int64_t>(path, key, text, count, "integer", parse_int);
}

std::vector<double> parse_numbers(const std::string& path, std::string_view key,
                                  std::string_view text, std::size_t count) {
    return parse_values<double>(path, key, text, count, "number", parse_double);
}

std::string_view as_text(std::span<const std::byte> head) {
    return {reinterpret_cast<const char*>(head.data()), head.size()};
}

bool looks_like_text(std::span<const std::byte> head) {
    return std::none_of(head.begin(), head.end(), [](std::byte b) {
        auto c = std::to_integer<unsigned char>(b);
        return (c < 0x20 && c != '\t' && c != '\r' && c != '\n' && c != '\f') ||
               c == 0x7f;
    });
}

bool has_key_line(std::string_view text, std::string_view key, char separator) {
    for (std::string_view line : split_lines(text)) {
        line = trim(line);
        if (!line.starts_with(key)) continue;
        std::string_view rest = trim(line.substr(key.size()));
        if (!rest.empty() && rest.front() == separator) return true;
    }
    return false;
}

}  // namespace volvis::io
