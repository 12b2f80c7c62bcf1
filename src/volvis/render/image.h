// Image: the renderer's output, premultiplied RGBA floats, rows top to bottom.
// Premultiplied colour and opacity is what compositing partial images (bricks) needs.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "volvis/util/color.h"

namespace volvis {

// std::allocator, except that an element made without a value is left unwritten (its
// storage holds an object of an implicit-lifetime type with no value set), so that
// std::vector<T, UnwrittenAllocator<T>>(n) only allocates.
template <typename T>
struct UnwrittenAllocator : std::allocator<T> {
    static_assert(std::is_trivially_destructible_v<T> && std::is_aggregate_v<T>);
    UnwrittenAllocator() = default;
    template <typename U>
    UnwrittenAllocator(const UnwrittenAllocator<U>&) noexcept {}

    template <typename U>
    void construct(U*) noexcept {}
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
        std::construct_at(p, std::forward<Args>(args)...);
    }
};

class Image {
  public:
    using Pixels = std::vector<Rgba, UnwrittenAllocator<Rgba>>;

    Image() = default;
    // Transparent black, no depth or depth at infinity.
    Image(int width, int height, bool with_depth = false)
        : Image(width, height, with_depth, Unwritten{}) {
        std::fill(pixels_.begin(), pixels_.end(), Rgba{});
    }
    // With its pixels not yet written (the depths at infinity): for the renderer, which
    // writes every pixel before it hands the image out, so that no core zeroes the
    // pixels first while the other threads wait.
    struct Unwritten {};
    Image(int width, int height, bool with_depth, Unwritten)
        : width_(width),
          height_(height),
          pixels_(std::size_t(width) * height),
          depth_(with_depth ? pixels_.size() : 0,
                 std::numeric_limits<float>::infinity()) {}

    int width() const { return width_; }
    int height() const { return height_; }
    Rgba& at(int x, int y) { return pixels_[std::size_t(y) * width_ + x]; }
    const Rgba& at(int x, int y) const { return pixels_[std::size_t(y) * width_ + x]; }
    const Pixels& pixels() const { return pixels_; }
    // Every pixel set to `value` (the depths left as they are).
    void fill(Rgba value) { std::fill(pixels_.begin(), pixels_.end(), value); }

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
    Pixels pixels_;
    std::vector<float> depth_;
};

}  // namespace volvis
