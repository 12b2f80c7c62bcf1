#include "volvis/io/mgh.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "nrrd_mha_test_support.h"
#include "reader_test_support.h"
#include "test_support.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {
namespace {

using testing::bytes_of;
using testing::problem_of;
using testing::ScratchDir;

struct MghSpec {
    int dims[3] = {4, 3, 2};
    int frames = 1;
    int type = 4;  // short
    std::int16_t ras_flag = 1;
    float spacing[3] = {0.5f, 0.75f, 2.f};
    int version = 1;
};

// The 284-byte header after FreeSurfer's description of the format (big-endian).
std::string mgh_header(const MghSpec& s) {
    std::string h = bytes_of(std::int32_t(s.version), true);
    for (int d : s.dims) h += bytes_of(std::int32_t(d), true);
    h += bytes_of(std::int32_t(s.frames), true) + bytes_of(std::int32_t(s.type), true) +
         bytes_of(std::int32_t(0), true) + bytes_of(s.ras_flag, true);
    for (float f : s.spacing) h += bytes_of(f, true);
    const float cosines[9] = {-1, 0, 0, 0, 0, -1, 0, 1, 0};  // FreeSurfer's LIA
    for (float f : cosines) h += bytes_of(f, true);
    h.resize(284, '\0');
    return h;
}

// Frame t holds i - 7 + 100 t at voxel i, as short.
std::string short_frames(int frames) {
    std::string data;
    for (int t = 0; t < frames; ++t)
        for (int i = 0; i < 24; ++i)
            data += bytes_of(std::int16_t(i - 7 + 100 * t), true);
    return data;
}

void expect_short_voxels(const Volume& v) {
    ASSERT_EQ(v.type(), VoxelType::Int16);
    ASSERT_EQ(v.dims(), (Vec3i{4, 3, 2}));
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x)
                EXPECT_EQ(v.value(x, y, z), float(x + 4 * (y + 3 * z) - 7));
}

TEST(Mgh, ReadsPlainAndGzipFilesWithTheirVoxelSize) {
    ScratchDir dir;
    const std::string file = mgh_header({}) + short_frames(1) + "tags after the data";
    testing::write_file(dir.file("a.mgh"), file);
    testing::write_file(dir.file("a.mgz"), testing::zlib_compress(file, true));
    testing::write_file(dir.file("gzip-named.mgh"), testing::zlib_compress(file, true));
    for (const char* name : {"a.mgh", "a.mgz", "gzip-named.mgh"}) {
        SCOPED_TRACE(name);
        FileList files;
        Volume v = read_volume(dir.file(name), {}, &files);
        EXPECT_EQ(files, FileList{dir.file(name)});
        expect_short_voxels(v);
        EXPECT_EQ(v.spacing(), (Vec3f{0.5f, 0.75f, 2.f}));
    }
}

TEST(Mgh, ReadsTheFirstFrameAndIgnoresTheVoxelSizeWithoutTheRasFlag) {
    ScratchDir dir;
    MghSpec s;
    s.frames = 3;
    s.ras_flag = 0;
    testing::write_file(dir.file("frames.mgz"),
                        testing::zlib_compress(mgh_header(s) + short_frames(3), true));
    Volume v = read_volume(dir.file("frames.mgz"));
    expect_short_voxels(v);
    EXPECT_EQ(v.spacing(), (Vec3f{1.f, 1.f, 1.f}));
}

TEST(Mgh, IntVoxelsBecomeFloat) {
    ScratchDir dir;
    MghSpec s;
    s.type = 1;
    std::string data;
    for (int i = 0; i < 24; ++i) data += bytes_of(std::int32_t(i * 100000 - 7), true);
    testing::write_file(dir.file("int.mgh"), mgh_header(s) + data);
    Volume v = read_volume(dir.file("int.mgh"));
    ASSERT_EQ(v.type(), VoxelType::Float32);
    EXPECT_EQ(v.value(3, 2, 1), 2299993.f);
    EXPECT_EQ(v.range().min, -7.f);
}

TEST(Mgh, BadFilesAreRefused) {
    ScratchDir dir;
    std::string path = dir.file("bad.mgz");
    auto problem = [&](const std::string& bytes) {
        testing::write_file(path, bytes);
        return problem_of(path);
    };
    MghSpec version;
    version.version = 2;
    EXPECT_EQ(problem(mgh_header(version) + short_frames(1)),
              "not an MGH file: version 2 where 1 is expected");
    MghSpec type;
    type.type = 6;
    EXPECT_EQ(problem(mgh_header(type) + short_frames(1)),
              "MGH type 6 is not read (types read: 0 uchar, 1 int, 3 float, 4 short)");
    EXPECT_EQ(problem(mgh_header({}) + short_frames(1).substr(0, 20)),
              "truncated: expected 48 bytes of voxel data, found 20");
    EXPECT_EQ(problem(mgh_header({}).substr(0, 100)),
              "truncated: an MGH header is 284 bytes, the file holds 100");
    std::string corrupt = testing::zlib_compress(mgh_header({}) + short_frames(1), true);
    corrupt.replace(10, corrupt.size() - 10, corrupt.size() - 10, '\xff');  // no deflate
    EXPECT_NE(problem(corrupt).find("corrupt gzip data"), std::string::npos);
    MghSpec frames;
    frames.frames = 0;
    EXPECT_EQ(problem(mgh_header(frames)), "frame count 0 is not positive");
}

TEST(Mgh, AVolumeOverTheMemoryBudgetIsRefused) {
    ScratchDir dir;
    MghSpec s;
    s.type = 0;
    s.dims[0] = s.dims[1] = s.dims[2] = 16;
    testing::write_file(
        dir.file("big.mgz"),
        testing::zlib_compress(mgh_header(s) + std::string(4096, '\2'), true));
    testing::expect_budget_honoured(dir.file("big.mgz"), 4096);
}

}  // namespace
}  // namespace volvis::io
