// PNG files for rendered images.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace volvis::io {

struct Rgba8Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> pixels;  // straight RGBA, rows top to bottom
};

// Writes through a temporary file and a rename; throws Error on failure.
void write_png(const std::string& path, const Rgba8Image& image);
// Reads any PNG, converted to 8-bit RGBA; throws Error naming the file on failure.
Rgba8Image read_png(const std::string& path);

}  // namespace volvis::io
