#include "volvis/io/nrrd.h"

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
using testing::tiny_nrrd;
using testing::with_max_memory;
using testing::write_file;
using testing::zlib_compress;

constexpr VoxelType kTypes[] = {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16,
                                VoxelType::Float32};

TEST(Nrrd, RoundTripsEveryTypeAttachedAndDetachedRawAndGzip) {
    ScratchDir dir;
    for (VoxelType type : kTypes) {
        Volume original = pattern_volume(type);
        for (const char* name : {"v.nrrd", "v.nhdr"}) {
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

TEST(Nrrd, WritesTheHeaderThatTheFormatDescribes) {
    ScratchDir dir;
    std::string path = dir.file("v.nrrd");
    write_volume(pattern_volume(VoxelType::Int16), path, gzip_option(true));
    std::string text = read_file(path);
    EXPECT_TRUE(text.starts_with("NRRD0004\n"));
    for (const char* line :
         {"\ntype: short\n", "\nsizes: 5 4 3\n", "\nspacings: 0.5 1.25 3.3\n",
          "\nendian: little\n", "\nencoding: gzip\n\n\x1f\x8b"})
        EXPECT_NE(text.find(line), std::string::npos) << line;
    write_volume(pattern_volume(VoxelType::UInt8), dir.file("d.nhdr"), gzip_option(true));
    EXPECT_NE(read_file(dir.file("d.nhdr")).find("\ndata file: d.raw.gz\n"),
              std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(dir.file("d.raw.gz")));
}

TEST(Nrrd, ReadsBigEndianShorts) {
    ScratchDir dir;
    std::string path = dir.file("be.nrrd");
    write_file(path,
               "NRRD0001\ntype: short\ndimension: 3\nsizes: 2 2 1\nendian: "
               "big\nencoding: raw\n\n"
               "\x01\x02\xff\xfe\x80\x00\x00\x7f"s);
    Volume v = read_volume(path);
    ASSERT_EQ(v.dims(), Vec3i(2, 2, 1));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    EXPECT_EQ(v.value(0, 0, 0), 258.f);
    EXPECT_EQ(v.value(1, 0, 0), -2.f);
    EXPECT_EQ(v.value(0, 1, 0), -32768.f);
    EXPECT_EQ(v.value(1, 1, 0), 127.f);
    EXPECT_EQ(v.range().min, -32768.f);
    EXPECT_EQ(v.range().max, 258.f);
}

TEST(Nrrd, ReadsDetachedHeaderWithSkipsRelativeToItsFolder) {
    ScratchDir dir;
    std::filesystem::create_directories(dir.path() / "data");
    write_file(dir.file("data/v.bin"), "first line\nsecond\nXYZ\x05\x06\x07\x08");
    std::string header = dir.file("v.nhdr");
    write_file(header,
               "NRRD0005\r\n# a comment\r\ntype: unsigned char\r\ndimension: 3\r\n"
               "sizes: 1 2 2\r\nspacings: 0.25 nan 2\r\nlineskip: 2\r\nbyte skip: 3\r\n"
               "encoding: raw\r\nmy key:=my value\r\ndata file: data/v.bin\r\n");
    Volume v = read_volume(header);
    ASSERT_EQ(v.dims(), Vec3i(1, 2, 2));
    EXPECT_EQ(v.spacing(), Vec3f(0.25f, 1.f, 2.f));
    EXPECT_EQ(v.value(0, 0, 0), 5.f);
    EXPECT_EQ(v.value(0, 1, 1), 8.f);
}

TEST(Nrrd, ByteSkipMinusOneTakesTheDataFromTheEnd) {
    ScratchDir dir;
    write_file(dir.file("v.raw"), "some prefix of any length\x09\x08\x07\x06");
    write_file(dir.file("v.nhdr"),
               "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 1 2\nencoding: raw\n"
               "byte skip: -1\ndatafile: v.raw\n");
    Volume v = read_volume(dir.file("v.nhdr"));
    EXPECT_EQ(v.value(0, 0, 0), 9.f);
    EXPECT_EQ(v.value(1, 0, 1), 6.f);
}

TEST(Nrrd, ReadsGzipMadeByZlib) {
    ScratchDir dir;
    std::string voxels =
        "\x10\x00\x20\x00\x30\x00\x00\x01\xff\xff\x00\x80"s;  // uint16 LE
    std::string path = dir.file("g.nrrd");
    write_file(path,
               "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 3 2 1\nendian: little\n"
               "encoding: gzip\n\n" +
                   zlib_compress(voxels, true));
    Volume v = read_volume(path);
    ASSERT_EQ(v.type(), VoxelType::UInt16);
    EXPECT_EQ(v.value(0, 0, 0), 16.f);
    EXPECT_EQ(v.value(2, 0, 0), 48.f);
    EXPECT_EQ(v.value(0, 1, 0), 256.f);
    EXPECT_EQ(v.value(1, 1, 0), 65535.f);
    EXPECT_EQ(v.value(2, 1, 0), 32768.f);
}

TEST(Nrrd, SpacingIsTheLengthOfEachSpaceDirection) {
    ScratchDir dir;
    std::string path = dir.file("s.nrrd");
    write_file(path,
               tiny_nrrd("space: left-posterior-superior\nspace directions: (0,0.5,0) "
                         "(-3,0,4) (0,0,-1.5)\nspace origin: (1,2,3)\nencoding: raw\n"
                         "kinds: domain domain domain\n"));
    Volume v = read_volume(path);
    EXPECT_EQ(v.spacing(), Vec3f(0.5f, 5.f, 1.5f));
    EXPECT_EQ(v.value(1, 1, 0), 4.f);
}

TEST(Nrrd, AcceptsDimensionFourWithASingleComponentFirstAxis) {
    ScratchDir dir;
    std::string path = dir.file("four.nrrd");
    write_file(path,
               "NRRD0004\ntype: float\ndimension: 4\nsizes: 1 1 2 1\nendian: little\n"
               "space directions: none (2,0,0) (0,3,0) (0,0,4)\nencoding: raw\n\n"
               "\x00\x00\x80\x3f\x00\x00\x00\xc0"s);  // 1.0f, -2.0f
    Volume v = read_volume(path);
    ASSERT_EQ(v.dims(), Vec3i(1, 2, 1));
    EXPECT_EQ(v.spacing(), Vec3f(2.f, 3.f, 4.f));
    EXPECT_EQ(v.value(0, 0, 0), 1.f);
    EXPECT_EQ(v.value(0, 1, 0), -2.f);
    write_file(
        path, "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 1 1 1\nencoding: raw\n\nab");
    expect_read_error(path, path,
                      "holds 2 values per voxel (dimension 4); VolVis reads one scalar "
                      "volume: take one with `unu slice -a 0 -p N`");
}

TEST(Nrrd, LoadsTheNucleonDataset) {
    VOLVIS_REQUIRE_DATASETS();
    Volume v = read_volume(testing::dataset_path("voreen/nucleon.nrrd"));
    EXPECT_EQ(v.dims(), Vec3i(41, 41, 41));
    EXPECT_EQ(v.type(), VoxelType::UInt8);
    EXPECT_EQ(v.spacing(), Vec3f(1.f, 1.f, 1.f));
    EXPECT_EQ(v.range().min, 0.f);
    EXPECT_EQ(v.range().max, 249.f);
}

TEST(Nrrd, SniffsTheMagicWhateverTheExtension) {
    ScratchDir dir;
    std::string path = dir.file("volume.bin");
    write_file(path, tiny_nrrd("encoding: raw\n"));
    EXPECT_EQ(read_volume(path).value(0, 1, 0), 3.f);
}

// Bad input: every case throws one line naming the file and the problem.

TEST(NrrdBadInput, TruncatedRawData) {
    ScratchDir dir;
    std::string path = dir.file("t.nrrd");
    write_file(path, tiny_nrrd("encoding: raw\n", "\1\2\3"));
    expect_read_error(path, path,
                      "truncated: header promises 4 bytes of voxel data, the file "
                      "holds 3");
}

TEST(NrrdBadInput, DataLongerThanTheHeaderSays) {
    ScratchDir dir;
    std::string path = dir.file("long.nrrd");
    write_file(path, tiny_nrrd("encoding: raw\n", "\1\2\3\4\5"));
    expect_read_error(path, path,
                      "header promises 4 bytes of voxel data, the file holds 5");
}

TEST(NrrdBadInput, TruncatedGzipData) {
    ScratchDir dir;
    std::string path = dir.file("t.nrrd");
    std::string stream = zlib_compress(std::string(4000, 'x'), true);
    write_file(
        path, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 10 20 20\nencoding: gzip\n\n" +
                  stream.substr(0, stream.size() - 12));
    expect_read_error(path, path, "truncated");
}

TEST(NrrdBadInput, CorruptGzipData) {
    ScratchDir dir;
    std::string path = dir.file("c.nrrd");
    write_file(path,
               tiny_nrrd("encoding: gzip\n", "\x1f\x8b\x08\x00 definitely not deflate"s));
    expect_read_error(path, path, "corrupt compressed data");
}

TEST(NrrdBadInput, GzipThatExpandsBeyondThePromisedSize) {
    ScratchDir dir;
    std::string path = dir.file("bomb.nrrd");
    write_file(path, tiny_nrrd("encoding: gz\n",
                               zlib_compress(std::string(32 << 20, 'A'), true)));
    expect_read_error(path, path, "expands beyond the 4 bytes");
}

TEST(NrrdBadInput, GzipTooSmallForThePromiseFailsBeforeAllocating) {
    ScratchDir dir;
    std::string path = dir.file("small.nrrd");
    write_file(path,
               "NRRD0004\ntype: float\ndimension: 3\nsizes: 1024 1024 1024\n"
               "endian: little\nencoding: gzip\n\n" +
                   zlib_compress("tiny", true));
    expect_read_error(path, path,
                      "bytes of compressed data cannot hold the 4294967296 bytes",
                      with_max_memory(UINT64_MAX));
}

TEST(NrrdBadInput, ZeroAndOverflowingSizes) {
    ScratchDir dir;
    std::string path = dir.file("z.nrrd");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 0 4 4\nencoding: raw\n\n");
    expect_read_error(path, path, "must all be positive");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4294967296 4294967296 2\n"
               "encoding: raw\n\nab");
    expect_read_error(path, path, "overflow");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 99999999999999999999 1 1\n"
               "encoding: raw\n\nab");
    expect_read_error(path, path, "'99999999999999999999' is not an integer");
}

TEST(NrrdBadInput, UnknownTypeAndEncoding) {
    ScratchDir dir;
    std::string path = dir.file("u.nrrd");
    write_file(path,
               "NRRD0004\ntype: block\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n");
    expect_read_error(path, path, "'block' is not supported");
    write_file(path, tiny_nrrd("encoding: bzip2\n"));
    expect_read_error(path, path, "'bzip2' is not supported (supported: raw, gzip)");
}

TEST(NrrdBadInput, WrongDimensionOrAxisCounts) {
    ScratchDir dir;
    std::string path = dir.file("d.nrrd");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 4\nencoding: raw\n\nabcd");
    expect_read_error(path, path, "dimension 1 is not supported");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n\nabcd");
    expect_read_error(path, path, "'sizes': has 2 entries for dimension 3");
    write_file(path, tiny_nrrd("spacings: 1 1\nencoding: raw\n"));
    expect_read_error(path, path, "'spacings': has 2 entries");
    write_file(path, tiny_nrrd("spacings: 1 0 1\nencoding: raw\n"));
    expect_read_error(path, path, "must be finite and positive");
}

TEST(NrrdBadInput, MissingDetachedDataFile) {
    ScratchDir dir;
    std::string path = dir.file("m.nhdr");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"
               "data file: nowhere.raw\n");
    expect_read_error(path, path, "nowhere.raw' does not exist");
}

TEST(NrrdBadInput, TruncatedDetachedDataNamesTheDataFile) {
    ScratchDir dir;
    write_file(dir.file("short.raw"), "abc");
    std::string path = dir.file("m.nhdr");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
               "data file: short.raw\n");
    expect_read_error(path, dir.file("short.raw"), "truncated");
}

TEST(NrrdBadInput, VolumeLargerThanTheMemoryBudget) {
    ScratchDir dir;
    std::string path = dir.file("big.nrrd");
    write_file(path, tiny_nrrd("encoding: raw\n"));
    expect_read_error(path, path, "more than the memory budget of 3", with_max_memory(3));
    write_file(path, tiny_nrrd("encoding: gzip\n", zlib_compress("\1\2\3\4", true)));
    expect_read_error(path, path, "more than the memory budget of 3", with_max_memory(3));
}

TEST(NrrdBadInput, HeaderWithoutData) {
    ScratchDir dir;
    std::string path = dir.file("h.nrrd");
    write_file(path,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n");
    expect_read_error(path, path, "no data");
    write_file(path, "NRRD0004");
    expect_read_error(path, path, "lacks the 'dimension' field");
    write_file(path, tiny_nrrd("encoding: raw\n", ""));
    expect_read_error(path, path, "truncated");
}

TEST(NrrdBadInput, GarbageLinesAndUnknownFields) {
    ScratchDir dir;
    std::string path = dir.file("g.nrrd");
    write_file(path, "NRRD0004\ntype: uchar\nhello world\n\n");
    expect_read_error(path, path, "line 3: expected 'field: value', found 'hello world'");
    write_file(path, "NRRD0004\n\x01\x02\x03\xff\n\n"s);
    expect_read_error(path, path, "line 2: expected 'field: value', found '????");
    write_file(path, tiny_nrrd("colour: blue\nencoding: raw\n"));
    expect_read_error(path, path, "unknown field 'colour'");
    write_file(path, tiny_nrrd("encoding: raw\nsizes: 2 2 1\n"));
    expect_read_error(path, path, "'sizes' appears twice");
    write_file(path,
               "NRRD0004\ntype: short\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\nab");
    expect_read_error(path, path, "lacks the 'endian' field");
    write_file(path,
               tiny_nrrd("space directions: (1,0,0) (0,x,0) (0,0,1)\nencoding: raw\n"));
    expect_read_error(path, path, "is not a vector of numbers");
    write_file(path, std::string(2 << 20, 'N'));
    expect_read_error(path, path, "not a NRRD file");
}

TEST(NrrdBadInput, HeaderLongerThanTheLimit) {
    ScratchDir dir;
    std::string path = dir.file("l.nrrd");
    std::string comments;
    while (comments.size() < (2 << 20)) comments += "# padding padding padding\n";
    write_file(path, "NRRD0004\n" + comments);
    expect_read_error(path, path, "no blank line ends the header within its first 1 MiB");
}

}  // namespace
}  // namespace volvis::io
