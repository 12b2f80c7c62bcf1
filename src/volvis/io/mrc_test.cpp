#include "volvis/io/mrc.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "reader_test_support.h"
#include "test_support.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {
namespace {

using testing::bytes_of;
using testing::problem_of;
using testing::ScratchDir;

struct MrcSpec {
    int n[3] = {4, 3, 2};  // columns, rows, sections
    int mode = 1;
    int axes[3] = {1, 2, 3};
    int samples[3] = {4, 3, 2};
    float cell[3] = {2.f, 6.f, 5.f};  // spacing 0.5, 2, 2.5
    int extended = 0;
    bool big = false;
    char stamp = 0x44;  // 0x44 little, 0x11 big, 0 none
    bool imod_unsigned = false;
};

// A header written word by word after the MRC2014 specification.
std::string mrc_header(const MrcSpec& s) {
    std::string h(1024, '\0');
    auto put = [&](std::size_t word, auto value) {
        h.replace(4 * word, 4, bytes_of(value, s.big));
    };
    for (int i = 0; i < 3; ++i) {
        put(0 + i, std::int32_t(s.n[i]));
        put(7 + i, std::int32_t(s.samples[i]));
        put(10 + i, s.cell[i]);
        put(13 + i, 90.f);
        put(16 + i, std::int32_t(s.axes[i]));
    }
    put(3, std::int32_t(s.mode));
    put(23, std::int32_t(s.extended));
    if (s.imod_unsigned) {
        put(38, std::int32_t(1146047817));
        put(39, std::int32_t(1));
    }
    h.replace(208, 4, "MAP ");
    h[212] = h[213] = s.stamp;
    return h;
}

// Stored value c + 4 r + 12 s at column c, row r, section s, as int16.
std::string int16_values(const MrcSpec& s) {
    std::string data;
    for (int i = 0; i < s.n[0] * s.n[1] * s.n[2]; ++i)
        data += bytes_of(std::int16_t(i - 5), s.big);
    return data;
}

TEST(Mrc, ReadsBothByteOrdersWithOrWithoutAStamp) {
    ScratchDir dir;
    for (auto [big, stamp] : {std::pair{false, '\x44'}, std::pair{true, '\x11'},
                              std::pair{true, '\0'}, std::pair{false, '\0'}}) {
        MrcSpec s;
        s.big = big;
        s.stamp = stamp;
        s.extended = 12;
        std::string path = dir.file("map.mrc");
        testing::write_file(path, mrc_header(s) + std::string(12, 'x') + int16_values(s));
        const std::string header = mrc_header(s);
        EXPECT_TRUE(sniff_mrc(std::as_bytes(std::span(header)), 1024));
        FileList files;
        Volume v = read_volume(path, {}, &files);
        EXPECT_EQ(files, FileList{path});
        ASSERT_EQ(v.type(), VoxelType::Int16);
        ASSERT_EQ(v.dims(), (Vec3i{4, 3, 2}));
        EXPECT_EQ(v.spacing(), (Vec3f{0.5f, 2.f, 2.5f}));
        for (int z = 0; z < 2; ++z)
            for (int y = 0; y < 3; ++y)
                for (int x = 0; x < 4; ++x)
                    EXPECT_EQ(v.value(x, y, z), float(x + 4 * y + 12 * z - 5));
    }
}

TEST(Mrc, ColumnsRowsAndSectionsGoWhereMapcMaprMapsSay) {
    ScratchDir dir;
    MrcSpec s;
    s.axes[0] = 2;  // columns along y, rows along z, sections along x
    s.axes[1] = 3;
    s.axes[2] = 1;
    std::string path = dir.file("permuted.map");
    testing::write_file(path, mrc_header(s) + int16_values(s));
    Volume v = read_volume(path);
    ASSERT_EQ(v.dims(), (Vec3i{2, 4, 3}));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r)
            for (int sec = 0; sec < 2; ++sec)
                EXPECT_EQ(v.value(sec, c, r), float(c + 4 * r + 12 * sec - 5));
    // MX, MY, MZ and the cell are along x, y, z whatever the order of the data.
    EXPECT_EQ(v.spacing(), (Vec3f{0.5f, 2.f, 2.5f}));
}

TEST(Mrc, BytesAreSignedUnlessImodSaysOtherwise) {
    ScratchDir dir;
    MrcSpec s;
    s.mode = 0;
    std::string data(24, '\xff');
    testing::write_file(dir.file("signed.mrc"), mrc_header(s) + data);
    Volume v = read_volume(dir.file("signed.mrc"));
    EXPECT_EQ(v.type(), VoxelType::Int16);  // int8, converted exactly
    EXPECT_EQ(v.value(0, 0, 0), -1.f);
    s.imod_unsigned = true;
    testing::write_file(dir.file("unsigned.mrc"), mrc_header(s) + data);
    v = read_volume(dir.file("unsigned.mrc"));
    EXPECT_EQ(v.type(), VoxelType::UInt8);
    EXPECT_EQ(v.value(0, 0, 0), 255.f);
}

TEST(Mrc, BadHeadersAreRefused) {
    ScratchDir dir;
    std::string path = dir.file("bad.mrc");
    auto problem = [&](const MrcSpec& s, const std::string& data) {
        testing::write_file(path, mrc_header(s) + data);
        return problem_of(path);
    };
    MrcSpec s;
    const std::string data = int16_values(s);
    MrcSpec complex = s;
    complex.mode = 3;
    EXPECT_EQ(problem(complex, data),
              "mode 3 is not read (modes read: 0 int8, 1 int16, 2 float32, 6 uint16)");
    MrcSpec axes = s;
    axes.axes[2] = 1;
    EXPECT_EQ(problem(axes, data),
              "MAPC/MAPR/MAPS 1 2 1 are not an order of the axes 1, 2, 3");
    EXPECT_EQ(problem(s, data.substr(0, 40)),
              "truncated: header promises 48 bytes of voxel data, the file holds 40");
    MrcSpec extended = s;
    extended.extended = 5000;
    EXPECT_EQ(problem(extended, data),
              "extended header of 5000 bytes (NSYMBT) does not fit in the file of 1072 "
              "bytes");
    MrcSpec negative = s;
    negative.n[1] = -3;
    EXPECT_EQ(problem(negative, data), "dimensions 4x-3x2 must all be positive");
    testing::write_file(path, mrc_header(s).substr(0, 300));
    EXPECT_EQ(problem_of(path),
              "truncated: an MRC header is 1024 bytes, the file has 300");
}

TEST(Mrc, AMapOverTheMemoryBudgetIsRefused) {
    ScratchDir dir;
    MrcSpec s;
    s.mode = 6;
    s.n[0] = s.n[1] = 16;
    s.n[2] = 8;
    testing::write_file(dir.file("big.mrc"), mrc_header(s) + std::string(4096, '\1'));
    testing::expect_budget_honoured(dir.file("big.mrc"), 4096);
}

}  // namespace
}  // namespace volvis::io
