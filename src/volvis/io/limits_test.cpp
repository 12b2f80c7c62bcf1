// Inputs at and past the limits of the readers: each gets its one-line Error naming the
// file and the problem, before anything of the promised size is allocated, or a defined
// result. The sanitizer build runs these too.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "dicom_test_support.h"
#include "nrrd_mha_test_support.h"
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
                        str_cat("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\n"
                                "encoding: gzip\n\n",
                                std::string(4096, 'x')));
    ReadOptions options;
    options.max_memory = 4095;
    EXPECT_EQ(problem_of(nrrd, options),
              "volume needs 4096 bytes, more than the memory budget of 4095 (see "
              "--max-memory)");
    options.max_memory = 4096;
    EXPECT_NE(problem_of(nrrd, options).find("corrupt"), std::string::npos);
}

// 4096 bytes of voxels i % 251, the size of each volume the budget tests read.
std::string budget_voxels() {
    std::string voxels(4096, '\0');
    for (std::size_t i = 0; i < voxels.size(); ++i) voxels[i] = char(i % 251);
    return voxels;
}

// Refused under a budget one byte short, before the data is read, with an error naming
// `named` (the file whose header gives the size), and read under the budget it just fits.
void expect_budget_honoured(const std::string& path, ReadOptions options = {},
                            std::string named = "") {
    SCOPED_TRACE(path);
    if (named.empty()) named = path;
    options.max_memory = 4095;
    try {
        read_volume(path, options);
        ADD_FAILURE() << "read without an error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  named +
                      ": volume needs 4096 bytes, more than the memory budget of 4095 "
                      "(see --max-memory)");
    }
    options.max_memory = 4096;
    EXPECT_EQ(read_volume(path, options).byte_size(), 4096u);
}

// A NIfTI-1 file of 16^3 uint8 voxels, written byte by byte after the standard.
std::string nifti_file(const std::string& voxels) {
    std::string file(352, '\0');  // the 348-byte header and 4 bytes of no extensions
    auto put = [&](std::size_t at, auto value) {
        std::memcpy(&file[at], &value, sizeof value);
    };
    put(0, std::int32_t(348));
    const std::int16_t dims[8] = {3, 16, 16, 16, 1, 1, 1, 1};
    std::memcpy(&file[40], dims, sizeof dims);
    put(70, std::int16_t(2));                          // DT_UINT8
    put(72, std::int16_t(8));                          // bits per voxel
    for (int i = 0; i < 8; ++i) put(76 + 4 * i, 1.f);  // pixdim
    put(108, 352.f);                                   // vox_offset
    std::memcpy(&file[344], "n+1", 4);
    return file + voxels;
}

TEST(Limits, EveryReaderRefusesAVolumeOverTheMemoryBudget) {
    ScratchDir dir;
    const std::string voxels = budget_voxels();
    const std::string gzipped = testing::zlib_compress(voxels, true);

    ReadOptions raw;
    raw.raw = RawLayout{{16, 16, 16}, VoxelType::UInt8};
    testing::write_file(dir.file("data.raw"), voxels);
    expect_budget_honoured(dir.file("data.raw"), raw);

    ReadOptions stack = raw;
    stack.raw->dims.z = 0;  // all slices found
    stack.slice_stack = true;
    for (int z = 0; z < 16; ++z)
        testing::write_file(dir.file("slice." + std::to_string(z + 1)),
                            voxels.substr(std::size_t(z) * 256, 256));
    expect_budget_honoured(dir.file("slice"), stack);

    testing::write_file(dir.file("a.fld"),
                        "# AVS field file\nndim=3\ndim1=16\ndim2=16\ndim3=16\n"
                        "data=byte\nfield=uniform\n\f\f" +
                            voxels);
    expect_budget_honoured(dir.file("a.fld"));

    const std::string nrrd = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\n";
    testing::write_file(dir.file("raw.nrrd"), nrrd + "encoding: raw\n\n" + voxels);
    expect_budget_honoured(dir.file("raw.nrrd"));
    testing::write_file(dir.file("gzip.nrrd"), nrrd + "encoding: gzip\n\n" + gzipped);
    expect_budget_honoured(dir.file("gzip.nrrd"));

    const std::string mha =
        "ObjectType = Image\nNDims = 3\nDimSize = 16 16 16\n"
        "ElementType = MET_UCHAR\n";
    testing::write_file(dir.file("raw.mha"), mha + "ElementDataFile = LOCAL\n" + voxels);
    expect_budget_honoured(dir.file("raw.mha"));
    testing::write_file(dir.file("zlib.mha"),
                        mha + "CompressedData = True\nElementDataFile = LOCAL\n" +
                            testing::zlib_compress(voxels, false));
    expect_budget_honoured(dir.file("zlib.mha"));

    testing::write_file(dir.file("voreen.dat"),
                        "ObjectFileName: data.raw\nResolution: 16 16 16\n"
                        "SliceThickness: 1 1 1\nFormat: UCHAR\n");
    // The Voreen header's data file is read as a raw file, and named.
    expect_budget_honoured(dir.file("voreen.dat"), {}, dir.file("data.raw"));

    // 16 x 16 x 8 uint16 voxels.
    testing::write_file(dir.file("tuwien.dat"),
                        std::string("\x10\0\x10\0\x08\0", 6) + voxels);
    expect_budget_honoured(dir.file("tuwien.dat"));

    testing::write_file(dir.file("a.nii"), nifti_file(voxels));
    expect_budget_honoured(dir.file("a.nii"));
    testing::write_file(dir.file("b.nii.gz"),
                        testing::zlib_compress(nifti_file(voxels), true));
    expect_budget_honoured(dir.file("b.nii.gz"));

    // Four int16 slices of 16 x 32 pixels, read as a folder.
    ScratchDir series;
    testing::dicom::SliceSpec spec;
    spec.columns = 16;
    spec.rows = 32;
    testing::dicom::write_series(series, spec, 4);
    expect_budget_honoured(series.path().string());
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
