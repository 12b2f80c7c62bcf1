// Image: the renderer's output, premultiplied RGBA floats, rows top to bottom.
// Premultiplied colour and opacity is what compositing partial images (bricks) needs.
#pragma once

#include <cstdint>
#include <vector>

#include "volvis/util/color.h"

namespace volvis {

class Image {
  public:
    Image() = default;
    Image(int width, int height)
        : width_(width), height_(height), pixels_(std::size_t(width) * height) {}

    int width() const { return width_; }
    int height() const { return height_; }
    Rgba& at(int x, int y) { return pixels_[std::size_t(y) * width_ + x]; }
    const Rgba& at(int x, int y) const { return pixels_[std::size_t(y) * width_ + x]; }
    const std::vector<Rgba>& pixels() const { return pixels_; }

    // Composites over an opaque or transparent background and quantises to 8-bit straight
    // RGBA, rows top to bottom.
    std::vector<std::uint8_t> to_rgba8(Rgba background) const;

  private:
    int width_ = 0, height_ = 0;
    std::vector<Rgba> pixels_;
};

}  // namespace volvis
