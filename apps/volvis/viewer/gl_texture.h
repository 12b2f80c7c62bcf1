// GlTexture: an OpenGL texture holding an 8-bit RGBA image, for ImGui to draw.
#pragma once

#include <cstdint>
#include <span>

namespace volvis::viewer {

class GlTexture {
  public:
    GlTexture();
    ~GlTexture();
    GlTexture(const GlTexture&) = delete;
    GlTexture& operator=(const GlTexture&) = delete;

    // Straight RGBA, rows top to bottom; `smooth` chooses linear over nearest filtering.
    void upload(int width, int height, std::span<const std::uint8_t> rgba, bool smooth);
    void* imgui_id() const;
    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0; }

  private:
    unsigned id_ = 0;
    int width_ = 0, height_ = 0;
};

}  // namespace volvis::viewer
