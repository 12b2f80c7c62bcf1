// Helpers for the key/value text headers of the classic formats (AVS field, Voreen .dat),
// on top of the generic ones in header_fields.h: key/value maps, strict lists of numbers
// with messages that name the file and the key, and sniffing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/io/header_fields.h"

namespace volvis::io {

// The lines of `text` without their line ends ("\n" or "\r\n"), the last one included
// whether or not it ends in "\n".
std::vector<std::string_view> split_lines(std::string_view text);

// The "key SEPARATOR value" lines of a header, keys lower-cased, keys and values trimmed.
// Text from '#' to the end of a line is a comment; lines without the separator are
// skipped.
using KeyValues = std::map<std::string, std::string, std::less<>>;
KeyValues parse_key_values(std::string_view text, char separator);
// The value of `key` (as the format spells it; looked up lower-cased); throws Error
// "PATH: header has no 'KEY<separator>' line" if it is absent.
const std::string& required_value(const KeyValues& values, const std::string& path,
                                  std::string_view key, char separator);

// Parses exactly `count` whitespace-separated integers (or numbers) from the value of
// `key`; throws Error "PATH: KEY 'TEXT' must be ..." if there are more, fewer, or one is
// malformed.
std::vector<std::int64_t> parse_integers(const std::string& path, std::string_view key,
                                         std::string_view text, std::size_t count);
std::vector<double> parse_numbers(const std::string& path, std::string_view key,
                                  std::string_view text, std::size_t count);

// The head bytes of a file as text, for sniffing.
std::string_view as_text(std::span<const std::byte> head);
// True if no byte of `head` is a control character other than tab, CR, LF and form feed:
// binary data almost always holds some.
bool looks_like_text(std::span<const std::byte> head);
// True if some line of `text` starts (after blanks) with `key` followed by optional
// blanks and `separator`, e.g. key "ndim" with separator '=' matches "  ndim = 3".
bool has_key_line(std::string_view text, std::string_view key, char separator);

}  // namespace volvis::io
