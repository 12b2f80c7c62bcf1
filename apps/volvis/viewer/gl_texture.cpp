#include "gl_texture.h"

#include <GL/gl.h>

#include <cstdint>

namespace volvis::viewer {

GlTexture::GlTexture() { glGenTextures(1, &id_); }

GlTexture::~GlTexture() { glDeleteTextures(1, &id_); }

void GlTexture::upload(int width, int height, std::span<const std::uint8_t> rgba,
                       bool smooth) {
    glBindTexture(GL_TEXTURE_2D, id_);
    GLint filter = smooth ? GL_LINEAR : GL_NEAREST;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 rgba.data());
    width_ = width;
    height_ = height;
}

void* GlTexture::imgui_id() const {
    return reinterpret_cast<void*>(static_cast<std::uintptr_t>(id_));
}

}  // namespace volvis::viewer
