#include "volvis/io/metaimage.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_support.h"
#include "volvis/io/nrrd_mha_test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using namespace std::string_literals;
using testing::expect_read_error;
using testing::expect_same_volume;
using testing::gzip_option;
using testing::pattern_volume;
using testing::read_file;
using testing::ScratchDir;
using testing::tiny_header;
using testing::with_max_memory;
using testing::write_file;
using testing::zlib_compress;

constexpr VoxelType kTypes[] = {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16,
                                VoxelType::Float32};

TEST(MetaImage, RoundTripsEveryTypeLocalAndDetachedRawAndCompressed) {
    ScratchDir dir;
    for (VoxelType type : kTypes) {
        Volume original = pattern_volume(type);
        for (const char* name : {"v.mha", "v.mhd"}) {
            for (bool gzip : {false, true}) {
                SCOPED_TRACE(::testing::Message()
                             << to_string(type) << " " << name << " gzip " << gzip);
                std::string path = dir.file(name);
                write_volume(original, path, gzip_option(gzip));
                expect_same_volume(read_volume(path), original);
            }
        }
    }
}

TEST(MetaImage, WritesTheKeysItsReaderAndItkExpect) {
    ScratchDir dir;
    write_volume(pattern_volume(VoxelType::UInt16), dir.file("v.mhd"), gzip_option(true));
    std::string text = read_file(dir.file("v.mhd"));
    EXPECT_TRUE(text.starts_with("ObjectType = Image\nNDims = 3\n"));
    for (const char* line :
         {"\nCompressedData = True\n", "\nDimSize = 5 4 3\n",
          "\nElementSpacing = 0.5 1.25 3.3\n", "\nElementType = MET_USHORT\n",
          "\nElementDataFile = v.zraw\n"})
        EXPECT_NE(text.find(line), std::string::npos) << line;
    EXPECT_TRUE(text.ends_with("ElementDataFile = v.zraw\n"));
}

TEST(MetaImage, ReadsBigEndianShortsWithElementSizeAndHeaderSize) {
    ScratchDir dir;
    write_file(dir.file("be.raw"), "skip\x01\x02\xff\xfe\x80\x00\x00\x7f"s);
    std::string path = dir.file("be.mhd");
    write_file(path,
               "NDims = 3\r\nDimSize = 1 2 2\r\nElementType = MET_SHORT\r\n"
               "ElementByteOrderMSB = True\r\nElementSize = 0.5 2 4\r\nHeaderSize = 4\r\n"
               "Offset = 0 0 0\r\nElementDataFile = be.raw\r\n");
    Volume v = read_volume(path);
    ASSERT_EQ(v.dims(), Vec3i(1, 2, 2));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    EXPECT_EQ(v.spacing(), Vec3f(0.5f, 2.f, 4.f));
    EXPECT_EQ(v.value(0, 0, 0), 258.f);
    EXPECT_EQ(v.value(0, 1, 0), -2.f);
    EXPECT_EQ(v.value(0, 0, 1), -32768.f);
    EXPECT_EQ(v.value(0, 1, 1), 127.f);
}

TEST(MetaImage, ElementSpacingWinsOverElementSize) {
    ScratchDir dir;
    std::string path = dir.file("s.mha");
    write_file(path, tiny_header("ElementSize = 9 9 9\nElementSpacing = 1 2.5 3\n") +
                         "\1\2\3\4");
    EXPECT_EQ(read_volume(path).spacing(), Vec3f(1.f, 2.5f, 3.f));
}

TEST(MetaImage, HeaderSizeMinusOneTakesTheDataFromTheEnd) {
    ScratchDir dir;
    write_file(dir.file("d.raw"), "a prefix of some length\x07\x08\x09\x0a");
    std::string path = dir.file("d.mhd");
    write_file(path, tiny_header("HeaderSize = -1\n", "d.raw"));
    Volume v = read_volume(path);
    EXPECT_EQ(v.value(0, 0, 0), 7.f);
    EXPECT_EQ(v.value(1, 1, 0), 10.f);
}

TEST(MetaImage, ReadsZlibCompressedLocalData) {
    ScratchDir dir;
    std::string voxels =
        "\x00\x00\x80\x3f\x00\x00\x00\xc0\x00\x00\x20\x41"s;  // 1, -2, 10
    std::string stream = zlib_compress(voxels, false);
    std::string path = dir.file("c.mha");
    write_file(path,
               "ObjectType = Image\nNDims = 3\nDimSize = 3 1 1\nElementType = MET_FLOAT\n"
               "BinaryDataByteOrderMSB = False\nCompressedData = True\n"
               "CompressedDataSize = " +
                   std::to_string(stream.size()) + "\nElementDataFile = LOCAL\n" +
                   stream + "trailing bytes beyond CompressedDataSize");
    Volume v = read_volume(path);
    ASSERT_EQ(v.type(), VoxelType::Float32);
    EXPECT_EQ(v.value(0, 0, 0), 1.f);
    EXPECT_EQ(v.value(1, 0, 0), -2.f);
    EXPECT_EQ(v.value(2, 0, 0), 10.f);
}

TEST(MetaImage, SniffsItsFirstKeyWhateverTheExtension) {
    ScratchDir dir;
    std::string path = dir.file("volume.hdr");
    write_file(path, tiny_header("") + "\1\2\3\4");
    EXPECT_EQ(read_volume(path).value(0, 1, 0), 3.f);
}

// Bad input: every case throws one line naming the file and the problem.

TEST(MetaImageBadInput, TruncatedAndOverlongRawData) {
    ScratchDir dir;
    std::string path = dir.file("t.mha");
    write_file(path, tiny_header("") + "\1\2\3");
    expect_read_error(path, path,
                      "truncated: header promises 4 bytes of voxel data, the file "
                      "holds 3");
    write_file(path, tiny_header("") + "\1\2\3\4\5");
    expect_read_error(path, path,
                      "header promises 4 bytes of voxel data, the file holds 5");
}

TEST(MetaImageBadInput, TruncatedCorruptAndOversizedCompressedData) {
    ScratchDir dir;
    std::string path = dir.file("c.mha");
    std::string stream = zlib_compress("\1\2\3\4", false);
    write_file(path, tiny_header("CompressedData = True\n") +
                         stream.substr(0, stream.size() - 3));
    expect_read_error(path, path, "truncated");
    write_file(path,
               tiny_header("CompressedData = True\nCompressedDataSize = 500\n") + stream);
    expect_read_error(path, path, "truncated: CompressedDataSize is 500, the file holds");
    write_file(path, tiny_header("CompressedData = True\n") + "not zlib at all");
    expect_read_error(path, path, "corrupt compressed data");
    write_file(path, tiny_header("CompressedData = True\n") +
                         zlib_compress(std::string(16 << 20, '\0'), false));
    expect_read_error(path, path, "expands beyond the 4 bytes");
}

TEST(MetaImageBadInput, ZeroAndOverflowingDimensions) {
    ScratchDir dir;
    std::string path = dir.file("z.mha");
    write_file(path,
               "NDims = 3\nDimSize = 4 0 4\nElementType = MET_UCHAR\nElementDataFile = "
               "LOCAL\n");
    expect_read_error(path, path, "must all be positive");
    write_file(path,
               "NDims = 3\nDimSize = 4294967296 4294967296 2\nElementType = MET_UCHAR\n"
               "ElementDataFile = LOCAL\nab");
    expect_read_error(path, path, "overflow");
}

TEST(MetaImageBadInput, UnsupportedTypesDimensionsAndChannels) {
    ScratchDir dir;
    std::string path = dir.file("u.mha");
    write_file(path,
               "NDims = 3\nDimSize = 1 1 1\nElementType = MET_STRING\n"
               "ElementDataFile = LOCAL\n12345678");
    expect_read_error(path, path, "ElementType: 'MET_STRING' is not supported");
    write_file(path,
               "NDims = 5\nDimSize = 1 1 1 1 4\nElementType = MET_UCHAR\n"
               "ElementDataFile = LOCAL\nabcd");
    expect_read_error(path, path, "NDims: 5 is not supported");
    write_file(path, tiny_header("ElementNumberOfChannels = 3\n") + std::string(12, 'x'));
    expect_read_error(path, path, "ElementNumberOfChannels: 3 is not supported");
    write_file(path, "ObjectType = Mesh\nNDims = 3\nElementDataFile = LOCAL\n");
    expect_read_error(path, path, "ObjectType: 'Mesh' is not Image");
    write_file(path, tiny_header("ElementSpacing = 1 -1 1\n") + "\1\2\3\4");
    expect_read_error(path, path, "ElementSpacing: -1 is not a finite positive spacing");
}

TEST(MetaImageBadInput, MissingDataFile) {
    ScratchDir dir;
    std::string path = dir.file("m.mhd");
    write_file(path, tiny_header("", "absent.raw"));
    expect_read_error(path, path, "absent.raw' does not exist");
}

TEST(MetaImageBadInput, VolumeLargerThanTheMemoryBudget) {
    ScratchDir dir;
    std::string path = dir.file("big.mha");
    write_file(path, tiny_header("") + "\1\2\3\4");
    expect_read_error(path, path, "more than the memory budget of 2", with_max_memory(2));
}

TEST(MetaImageBadInput, HeaderWithoutDataOrWithGarbage) {
    ScratchDir dir;
    std::string path = dir.file("h.mha");
    write_file(
        path,
        "ObjectType = Image\nNDims = 3\nDimSize = 2 2 1\nElementType = MET_UCHAR\n");
    expect_read_error(path, path,
                      "no data: the header ends without an ElementDataFile line");
    write_file(path, "ObjectType = Image\nNDims = 3\nthis line has no equals sign\n");
    expect_read_error(path, path, "line 3: expected 'Key = Value', found 'this line has");
    write_file(path, tiny_header("CompressedData = perhaps\n"));
    expect_read_error(path, path, "CompressedData: 'perhaps' is not True or False");
    write_file(path, tiny_header("DimSize = 2 two 1\n"));
    expect_read_error(path, path, "DimSize: 'two' is not an integer");
    write_file(path, tiny_header(""));
    expect_read_error(path, path, "truncated");
}

}  // namespace
}  // namespace volvis::io
