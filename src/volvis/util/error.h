// The one exception type of the library. Its message is a single line that names the
// file (or other subject) and the problem, ready for the command line to print.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace volvis {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
    // "subject: problem", e.g. "head.fld: header promises 4194304 bytes, file holds
    // 1000".
    Error(std::string_view subject, std::string_view problem)
        : std::runtime_error(std::string(subject) + ": " + std::string(problem)) {}
};

// Concatenates any streamable values into a string: str_cat("dim1=", 0, " is not
// positive").
template <typename... Args>
std::string str_cat(const Args&... args) {
    std::ostringstream out;
    (out << ... << args);
    return out.str();
}

}  // namespace volvis
