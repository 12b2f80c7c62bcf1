// Parsing helpers for the text headers of NRRD and MetaImage files: bounded reading of
// the header, strict number parsing, and quoting file text safely in one-line messages.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace volvis::io {

// Text headers longer than this are refused, so a huge binary file is never read as text.
constexpr std::uint64_t kMaxHeaderBytes = 1 << 20;

// The first min(file size, kMaxHeaderBytes) bytes of a file; throws Error naming it.
std::string read_header_text(const std::string& path, std::uint64_t file_size);

// The whole of a text file (JSON metadata, an XML) of at most `max_bytes`; a larger one is
// refused before it is read ("WHAT of N bytes is too large").
std::string read_small_text_file(const std::string& path, std::uint64_t max_bytes,
                                 std::string_view what);

// Splits off the next line of `text` starting at `*pos` (without "\n" or "\r\n") and
// moves `*pos` past its end; nullopt when `*pos` is at the end or the line has no "\n".
std::optional<std::string_view> next_line(std::string_view text, std::size_t* pos);

std::string_view trim(std::string_view s);
std::string lowercase(std::string_view s);
std::vector<std::string_view> split_words(std::string_view s);

// The whole of `s` as a number, or nullopt (also on overflow or trailing characters).
std::optional<std::int64_t> parse_int(std::string_view s);
std::optional<double> parse_double(std::string_view s);

// The shortest decimal text that reads back as exactly `value`.
std::string exact_float_text(float value);
std::string exact_double_text(double value);  // negative zero as "0"

// `s` quoted and cut to a few dozen printable characters, for error messages.
std::string quoted_excerpt(std::string_view s);

// Numbers of a header field, or Error "PATH: WHAT: 'TEXT' is not an integer" (or "a
// number"); `what` names the field as the format's messages do.
std::int64_t int_value(const std::string& path, std::string_view what,
                       std::string_view value);
std::vector<std::int64_t> int_values(const std::string& path, std::string_view what,
                                     std::string_view value);
std::vector<double> double_values(const std::string& path, std::string_view what,
                                  std::string_view value);

// `name` as written in a header: absolute, or relative to the header's folder.
std::string path_beside(const std::string& header_path, std::string_view name);

}  // namespace volvis::io
