#include "volvis/io/tiff.h"

#include <gtest/gtest.h>
#include <tiffio.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;

struct PageSpec {
    std::uint32_t width = 5, height = 4;
    std::uint16_t bits = 16, format = SAMPLEFORMAT_UINT, samples = 1;
    std::uint16_t compression = COMPRESSION_LZW;
    bool tiled = false;
};

// Pixel (x, y) of the page with number `page` holds 1000 page + 10 y + x.
double pixel_value(int page, int x, int y) { return 1000.0 * page + 10.0 * y + x; }

template <typename T>
void write_page(TIFF* tiff, const PageSpec& spec, int page) {
    TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, spec.width);
    TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, spec.height);
    TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, spec.bits);
    TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, spec.samples);
    TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, spec.format);
    TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC,
                 spec.samples == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tiff, TIFFTAG_COMPRESSION, spec.compression);
    std::vector<T> pixels;
    for (std::uint32_t y = 0; y < spec.height; ++y)
        for (std::uint32_t x = 0; x < spec.width; ++x)
            for (int s = 0; s < spec.samples; ++s)
                pixels.push_back(T(pixel_value(page, int(x), int(y))));
    if (!spec.tiled) {
        TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP,
                     3);  // several strips, the last one short
        for (std::uint32_t y = 0; y < spec.height; ++y)
            ASSERT_EQ(
                TIFFWriteScanline(tiff, &pixels[y * spec.width * spec.samples], y, 0), 1);
    } else {
        const std::uint32_t tile = 16;
        TIFFSetField(tiff, TIFFTAG_TILEWIDTH, tile);
        TIFFSetField(tiff, TIFFTAG_TILELENGTH, tile);
        std::vector<T> buffer(tile * tile);
        for (std::uint32_t ty = 0; ty < spec.height; ty += tile)
            for (std::uint32_t tx = 0; tx < spec.width; tx += tile) {
                for (std::uint32_t y = 0; y < tile; ++y)
                    for (std::uint32_t x = 0; x < tile; ++x)
                        buffer[y * tile + x] =
                            tx + x < spec.width && ty + y < spec.height
                                ? pixels[(ty + y) * spec.width + tx + x]
                                : T(0);
                ASSERT_GE(TIFFWriteTile(tiff, buffer.data(), tx, ty, 0, 0), 0);
            }
    }
    ASSERT_TRUE(TIFFWriteDirectory(tiff));
}

// Writes pages numbered first, first + 1, ... to one file.
template <typename T>
void write_tiff(const std::string& path, const std::vector<PageSpec>& pages,
                int first = 0) {
    TIFF* tiff = TIFFOpen(path.c_str(), "w");
    ASSERT_NE(tiff, nullptr) << path;
    for (std::size_t i = 0; i < pages.size(); ++i)
        write_page<T>(tiff, pages[i], first + int(i));
    TIFFClose(tiff);
}

void expect_page(const Volume& v, int z, int page) {
    for (int y = 0; y < v.dims().y; ++y)
        for (int x = 0; x < v.dims().x; ++x)
            ASSERT_EQ(v.value(x, y, z), float(pixel_value(page, x, y))) << x << "," << y;
}

void expect_error(const std::string& path, const std::string& part) {
    try {
        read_tiff(path, {});
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_NE(message.find(part), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(Tiff, ReadsTheStripsOfAMultiPageFile) {
    ScratchDir dir;
    write_tiff<std::uint16_t>(dir.file("stack.tif"),
                              {PageSpec{}, PageSpec{}, PageSpec{}});
    Volume v = read_volume(dir.file("stack.tif"));
    ASSERT_EQ(v.dims(), (Vec3i{5, 4, 3}));
    EXPECT_EQ(v.type(), VoxelType::UInt16);
    for (int z = 0; z < 3; ++z) expect_page(v, z, z);
}

TEST(Tiff, ReadsTilesAndEveryGreyType) {
    ScratchDir dir;
    PageSpec tiled;
    tiled.width = 20;  // tiles of 16 reach past both edges
    tiled.height = 18;
    tiled.bits = 8;
    tiled.tiled = true;
    tiled.compression = COMPRESSION_ADOBE_DEFLATE;
    write_tiff<std::uint8_t>(dir.file("tiled.tiff"), {tiled});
    Volume v = read_volume(dir.file("tiled.tiff"));
    ASSERT_EQ(v.dims(), (Vec3i{20, 18, 1}));
    EXPECT_EQ(v.type(), VoxelType::UInt8);
    expect_page(v, 0, 0);

    PageSpec signed16, float32;
    signed16.format = SAMPLEFORMAT_INT;
    float32.bits = 32;
    float32.format = SAMPLEFORMAT_IEEEFP;
    write_tiff<std::int16_t>(dir.file("i16.tif"), {signed16, signed16}, -1);
    write_tiff<float>(dir.file("f32.tif"), {float32});
    v = read_volume(dir.file("i16.tif"));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    expect_page(v, 0, -1);  // negative values
    v = read_volume(dir.file("f32.tif"));
    EXPECT_EQ(v.type(), VoxelType::Float32);
    expect_page(v, 0, 0);
}

TEST(Tiff, OrdersAFolderByTheNumberInTheNames) {
    ScratchDir dir;
    for (int number : {10, 2, 9, 1}) {
        write_tiff<std::uint16_t>(dir.file(str_cat("scan", number, ".tif")), {PageSpec{}},
                                  number);
    }
    Volume v = read_volume(dir.path().string());
    ASSERT_EQ(v.dims(), (Vec3i{5, 4, 4}));
    int expected[] = {1, 2, 9, 10};  // not the name order 1, 10, 2, 9
    for (int z = 0; z < 4; ++z) expect_page(v, z, expected[z]);
    FileList files;
    read_volume(dir.path().string(), {}, &files);
    EXPECT_EQ(files, (FileList{dir.file("scan1.tif"), dir.file("scan2.tif"),
                               dir.file("scan9.tif"), dir.file("scan10.tif")}));
}

TEST(Tiff, RefusesBadInput) {
    ScratchDir dir;
    PageSpec small;
    small.width = 3;
    write_tiff<std::uint16_t>(dir.file("mixed.tif"), {PageSpec{}, small});
    expect_error(dir.file("mixed.tif"),
                 "mixed.tif: page 2 is 3 x 4 uint16, page 1 is 5 x 4 uint16");

    PageSpec rgb;
    rgb.bits = 8;
    rgb.samples = 3;
    write_tiff<std::uint8_t>(dir.file("rgb.tif"), {rgb});
    expect_error(dir.file("rgb.tif"), "rgb.tif: unsupported: 3 samples per pixel");

    PageSpec odd;
    odd.bits = 24;
    write_tiff<std::uint32_t>(dir.file("u24.tif"), {odd});
    expect_error(dir.file("u24.tif"), "u24.tif: unsupported samples: 24-bit unsigned");

    PageSpec raw;
    raw.compression = COMPRESSION_NONE;
    write_tiff<std::uint16_t>(dir.file("cut.tif"), {raw});
    std::filesystem::resize_file(dir.file("cut.tif"), 20);
    expect_error(dir.file("cut.tif"), "cut.tif: ");

    testing::write_file(dir.file("not.tif"), std::string("II*\0garbage", 11));
    expect_error(dir.file("not.tif"), "not.tif: cannot open as TIFF");
}

TEST(Tiff, RefusesBadFolders) {
    {
        ScratchDir dir;
        expect_error(dir.path().string(), "no .tif or .tiff files in this folder");
    }
    {
        ScratchDir dir;
        PageSpec small;
        small.height = 2;
        write_tiff<std::uint16_t>(dir.file("s1.tif"), {PageSpec{}});
        write_tiff<std::uint16_t>(dir.file("s2.tif"), {small});
        expect_error(
            dir.path().string(),
            "s2.tif: slice is 5 x 2 uint16, the first slice s1.tif is 5 x 4 uint16");
    }
    {
        ScratchDir dir;
        write_tiff<std::uint16_t>(dir.file("s1.tif"), {PageSpec{}});
        write_tiff<std::uint16_t>(dir.file("s01.tif"), {PageSpec{}});
        expect_error(dir.path().string(), "have the same slice number 1");
    }
    {
        ScratchDir dir;
        write_tiff<std::uint16_t>(dir.file("s1.tif"), {PageSpec{}});
        write_tiff<std::uint16_t>(dir.file("overview.tif"), {PageSpec{}});
        expect_error(dir.path().string(),
                     "overview.tif: no slice number in the file name");
    }
    {
        ScratchDir dir;
        write_tiff<std::uint16_t>(dir.file("s1.tif"), {PageSpec{}});
        write_tiff<std::uint16_t>(dir.file("s2.tif"), {PageSpec{}, PageSpec{}});
        expect_error(dir.path().string(), "s2.tif: has several pages");
    }
}

TEST(Tiff, RefusesAVolumeOverTheMemoryBudget) {
    // Three pages of 5 x 4 uint16: 120 bytes, in one file and as a folder of slices.
    ScratchDir dir, folder;
    write_tiff<std::uint16_t>(dir.file("pages.tif"),
                              {PageSpec{}, PageSpec{}, PageSpec{}});
    for (int number : {1, 2, 3})
        write_tiff<std::uint16_t>(folder.file(str_cat("s", number, ".tif")), {PageSpec{}},
                                  number);
    for (const std::string& path : {dir.file("pages.tif"), folder.path().string()}) {
        ReadOptions options;
        options.max_memory = 119;
        try {
            read_volume(path, options);
            ADD_FAILURE() << "no error for " << path;
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()),
                      path +
                          ": volume needs 120 bytes, more than the memory budget of "
                          "119 (see --max-memory)");
        }
        options.max_memory = 120;
        EXPECT_EQ(read_volume(path, options).byte_size(), 120u);
    }
}

}  // namespace
}  // namespace volvis::io
