// Image: the renderer's output, premultiplied RGBA floats, rows top to bottom.
// Premultiplied colour and opacity is what compositing partial images (bricks) needs.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "volvis/util/color.h"

namespace volvis {

class Image {
  public:
    Image() = default;
    Image(int width, int height, bool with_depth = false)
        : width_(width),
          height_(height),
          pixels_(std::size_t(width) * height),
          depth_(with_depth ? pixels_.size() : 0,
                 std::numeric_limits<float>::infinity()) {}

    int width() const { return width_; }
    int height() const { return height_; }
    Rgba& at(int x, int y) { return pixels_[std::size_t(y) * width_ + x]; }
    const Rgba& at(int x, int y) const { return pixels_[std::size_t(y) * width_ + x]; }
    const std::vector<Rgba>& pixels() const { return pixels_; }

    // Per-pixel depth (world distance along the ray), present if the image was made with
    // it.
    bool has_depth() const { return !depth_.empty(); }
    float& depth(int x, int y) { return depth_[std::size_t(y) * width_ + x]; }
    float depth(int x, int y) const { return depth_[std::size_t(y) * width_ + x]; }

    // Composites over an opaque or transparent background and quantises to 8-bit straight
    // RGBA, rows top to bottom.
    std::vector<std::uint8_t> to_rgba8(Rgba background) const;

  private:
    int width_ = 0, height_ = 0;
    std::vector<Rgba> pixels_;
    std::vector<float> depth_;
};

}  // namespace volvis
