// Inputs at and past the limits of the readers: each gets its one-line Error naming the
// file and the problem, before anything of the promised size is allocated, or a defined
// result. The sanitizer build runs these too.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <string>

#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;

const std::string kRegressions = VOLVIS_SOURCE_DIR "/fuzz/regressions/";

// The problem read_volume reports for `path`, without the path and ": " it starts with.
std::string problem_of(const std::string& path, const ReadOptions& options = {}) {
    try {
        read_volume(path, options);
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        return message.substr(std::min(message.size(), path.size() + 2));
    }
    return "(read without an error)";
}

std::string regression_problem(const std::string& name) {
    return problem_of(kRegressions + name);
}

TEST(Limits, DimensionsWhoseProductOverflowsAreRefused) {
    EXPECT_EQ(regression_problem("overflow-dims.nrrd"),
              "dimensions 4294967296x4294967296x4294967296 overflow");
    EXPECT_EQ(
        regression_problem("overflow-dims-product.nrrd"),
        "dimensions 3037000500x3037000500x2 overflow");  // each fits, the product not
    EXPECT_EQ(regression_problem("overflow-dims.fld"),
              "dimensions 2147483647x2147483647x2147483647 overflow");
    EXPECT_EQ(regression_problem("overflow-dims.mha"),
              "dimensions 4294967295x4294967295x4294967295 overflow");
    // Headerless data: the layout given on the command line.
    ScratchDir dir;
    testing::write_file(dir.file("data.raw"), "1234");
    ReadOptions options;
    options.raw = RawLayout{{INT_MAX, INT_MAX, INT_MAX}, VoxelType::Float32};
    EXPECT_EQ(problem_of(dir.file("data.raw"), options),
              "dimensions 2147483647x2147483647x2147483647 overflow");
}

TEST(Limits, AHeaderPromisingMoreDataThanTheFileHoldsIsRefused) {
    EXPECT_EQ(
        regression_problem("truncated-data.nrrd"),
        "truncated: header promises 262144 bytes of voxel data, the file holds 1000");
    EXPECT_EQ(
        regression_problem("truncated-data.mha"),
        "truncated: header promises 524288 bytes of voxel data, the file holds 1000");
    EXPECT_EQ(regression_problem("truncated-data.fld"),
              "truncated: 64x64x64 int16 voxels need 524288 bytes after the 82-byte "
              "header, the file has 1000");
    EXPECT_EQ(regression_problem("tuwien-wrong-size.dat"),
              "truncated: 64x64x64 uint16 voxels need 524288 bytes after the 6-byte "
              "header, the file has 100");
    EXPECT_EQ(
        regression_problem("resolution-beyond-the-file.dat"),
        "truncated: 100000x100000x100000 float32 voxels need 4000000000000000 bytes "
        "after the 0-byte header, the file has 94");
    EXPECT_EQ(regression_problem("gzip-truncated.nrrd"),
              "truncated: compressed data ends after 29 of 4096 bytes of voxel data");
    // Compressed data too short for the promised size even at deflate's best ratio is
    // refused without inflating it.
    EXPECT_EQ(
        regression_problem("gzip-too-short-for-the-size.nrrd"),
        "truncated: 38 bytes of compressed data cannot hold the 4294967296 bytes of "
        "voxel data the header promises");
}

TEST(Limits, CompressedDataExpandingBeyondThePromisedSizeIsRefused) {
    // 1 MiB of zeros where the header promises 4 voxels.
    for (const char* name :
         {"gzip-expands-beyond-size.nrrd", "zlib-expands-beyond-size.mha"})
        EXPECT_EQ(regression_problem(name),
                  "compressed data expands beyond the 4 bytes of voxel data the header "
                  "promises")
            << name;
}

TEST(Limits, AVolumeOverTheMemoryBudgetIsRefusedBeforeItsDataIsRead) {
    ScratchDir dir;
    // The compressed data is not deflate at all: reading it would fail otherwise.
    std::string nrrd = dir.file("big.nrrd");
    testing::write_file(nrrd,
                        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\n"
                        "encoding: gzip\n\n" +
                            std::string(4096, 'x'));
    ReadOptions options;
    options.max_memory = 4095;
    EXPECT_EQ(problem_of(nrrd, options),
              "volume needs 4096 bytes, more than the memory budget of 4095 (see "
              "--max-memory)");
    options.max_memory = 4096;
    EXPECT_NE(problem_of(nrrd, options).find("corrupt"), std::string::npos);
}

TEST(Limits, NanAndInfiniteFloatVoxelsAreKeptAndLeftOutOfTheRange) {
    // Voxels NaN, 1, +inf, 2, -inf, 3, NaN, 4.
    Volume v = read_volume(kRegressions + "nan-inf-voxels.nrrd");
    ASSERT_EQ(v.type(), VoxelType::Float32);
    ASSERT_EQ(v.voxel_count(), 8u);
    const float* voxels = v.data<float>();
    EXPECT_TRUE(std::isnan(voxels[0]));
    EXPECT_EQ(voxels[1], 1.f);
    EXPECT_EQ(voxels[2], INFINITY);
    EXPECT_EQ(voxels[4], -INFINITY);
    EXPECT_EQ(voxels[7], 4.f);
    EXPECT_EQ(v.range().min, 1.f);
    EXPECT_EQ(v.range().max, 4.f);
}

}  // namespace
}  // namespace volvis::io
