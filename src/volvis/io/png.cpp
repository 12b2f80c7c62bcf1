#include "volvis/io/png.h"

#include <png.h>

#include <cstring>
#include <fstream>

#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

// libpng reports errors through a callback that must not return; throwing out of it is
// the documented C++ alternative to longjmp.
[[noreturn]] void throw_png_error(png_structp png, png_const_charp message) {
    const std::string* path = static_cast<const std::string*>(png_get_error_ptr(png));
    throw Error(*path, str_cat("PNG error: ", message));
}
void ignore_png_warning(png_structp, png_const_charp) {}

}  // namespace

void write_png(const std::string& path, const Rgba8Image& image) {
    AtomicFile file(path);
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&path),
                                throw_png_error, ignore_png_warning);
    png_infop info = png_create_info_struct(png);
    try {
        png_set_write_fn(
            png, &file.stream(),
            [](png_structp p, png_bytep data, png_size_t n) {
                static_cast<std::ostream*>(png_get_io_ptr(p))
                    ->write(reinterpret_cast<const char*>(data), std::streamsize(n));
            },
            [](png_structp p) {
                static_cast<std::ostream*>(png_get_io_ptr(p))->flush();
            });
        png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
                     PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_write_info(png, info);
        for (int y = 0; y < image.height; ++y)
            png_write_row(png, image.pixels.data() + std::size_t(y) * image.width * 4);
        png_write_end(png, nullptr);
    } catch (...) {
        png_destroy_write_struct(&png, &info);
        throw;
    }
    png_destroy_write_struct(&png, &info);
    file.commit();
}

Rgba8Image read_png(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open");
    png_byte signature[8] = {};
    in.read(reinterpret_cast<char*>(signature), 8);
    if (in.gcount() != 8 || png_sig_cmp(signature, 0, 8) != 0)
        throw Error(path, "not a PNG file");
    png_structp png =
        png_create_read_struct(PNG_LIBPNG_VER_STRING, const_cast<std::string*>(&path),
                               throw_png_error, ignore_png_warning);
    png_infop info = png_create_info_struct(png);
    Rgba8Image image;
    try {
        png_set_read_fn(png, &in, [](png_structp p, png_bytep data, png_size_t n) {
            auto* s = static_cast<std::ifstream*>(png_get_io_ptr(p));
            s->read(reinterpret_cast<char*>(data), std::streamsize(n));
            if (std::size_t(s->gcount()) != n) png_error(p, "truncated file");
        });
        png_set_sig_bytes(png, 8);
        png_read_info(png, info);
        png_set_expand(png);
        png_set_strip_16(png);
        png_set_gray_to_rgb(png);
        png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
        png_read_update_info(png, info);
        image.width = int(png_get_image_width(png, info));
        image.height = int(png_get_image_height(png, info));
        image.pixels.resize(std::size_t(image.width) * image.height * 4);
        for (int y = 0; y < image.height; ++y)
            png_read_row(png, image.pixels.data() + std::size_t(y) * image.width * 4,
                         nullptr);
    } catch (...) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw;
    }
    png_destroy_read_struct(&png, &info, nullptr);
    return image;
}

}  // namespace volvis::io
