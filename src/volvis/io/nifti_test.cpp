#include "volvis/io/nifti.h"

#include <gtest/gtest.h>
#include <nifti2_io.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <vector>

#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;

struct Spec {
    std::int64_t nx = 4, ny = 3, nz = 2, nt = 1;
    int datatype = DT_INT16;
    double slope = 0.0, intercept = 0.0;
    int file_type =
        NIFTI_FTYPE_NIFTI1_1;  // _2 for a .hdr/.img pair, NIFTI2_* for NIfTI-2
    int units = NIFTI_UNITS_MM;
};

// Voxel i of volume t holds i + 100 t.
template <typename T>
void write_nifti(const std::string& path, const Spec& spec) {
    const std::int64_t dims[8] = {
        spec.nt > 1 ? 4 : 3, spec.nx, spec.ny, spec.nz, spec.nt, 1, 1, 1};
    nifti_image* image = nifti_make_new_nim(dims, spec.datatype, 1);
    ASSERT_NE(image, nullptr);
    T* data = static_cast<T*>(image->data);
    for (std::int64_t i = 0; i < image->nvox; ++i)
        data[i] = T(i % (spec.nx * spec.ny * spec.nz) +
                    100 * (i / (spec.nx * spec.ny * spec.nz)));
    image->dx = image->pixdim[1] = 0.5;
    image->dy = image->pixdim[2] = 0.75;
    image->dz = image->pixdim[3] = 2.0;
    image->xyz_units = spec.units;
    image->scl_slope = spec.slope;
    image->scl_inter = spec.intercept;
    image->nifti_type = spec.file_type;
    ASSERT_EQ(nifti_set_filenames(image, path.c_str(), 0, 1), 0) << path;
    nifti_image_write(image);
    nifti_image_free(image);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
}

void expect_voxels(const Volume& v, float slope = 1.f, float intercept = 0.f) {
    ASSERT_EQ(v.dims(), (Vec3i{4, 3, 2}));
    EXPECT_FLOAT_EQ(v.spacing().x, 0.5f);
    EXPECT_FLOAT_EQ(v.spacing().y, 0.75f);
    EXPECT_FLOAT_EQ(v.spacing().z, 2.f);
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x)
                EXPECT_FLOAT_EQ(v.value(x, y, z),
                                float(x + 4 * (y + 3 * z)) * slope + intercept);
}

void expect_error(const std::string& path, const std::string& part) {
    try {
        read_nifti(path, {});
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
        EXPECT_NE(message.find(part), std::string::npos) << message;
    }
}

TEST(Nifti, KeepsTheFourNativeTypes) {
    ScratchDir dir;
    Spec spec;
    spec.datatype = DT_UINT8;
    write_nifti<std::uint8_t>(dir.file("u8.nii"), spec);
    spec.datatype = DT_INT16;
    write_nifti<std::int16_t>(dir.file("i16.nii"), spec);
    spec.datatype = DT_UINT16;
    write_nifti<std::uint16_t>(dir.file("u16.nii"), spec);
    spec.datatype = DT_FLOAT32;
    write_nifti<float>(dir.file("f32.nii"), spec);
    for (auto [name, type] :
         {std::pair{"u8.nii", VoxelType::UInt8}, std::pair{"i16.nii", VoxelType::Int16},
          std::pair{"u16.nii", VoxelType::UInt16},
          std::pair{"f32.nii", VoxelType::Float32}}) {
        Volume v = read_volume(dir.file(name));
        EXPECT_EQ(v.type(), type) << name;
        expect_voxels(v);
    }
}

TEST(Nifti, ReadsNifti2GzipAndPairs) {
    ScratchDir dir;
    Spec spec;
    write_nifti<std::int16_t>(dir.file("one.nii.gz"), spec);
    spec.file_type = NIFTI_FTYPE_NIFTI1_2;
    write_nifti<std::int16_t>(dir.file("pair.hdr"), spec);
    spec.file_type = NIFTI_FTYPE_NIFTI2_1;
    write_nifti<std::int16_t>(dir.file("two.nii"), spec);
    for (const char* name : {"one.nii.gz", "pair.hdr", "pair.img", "two.nii"}) {
        SCOPED_TRACE(name);
        expect_voxels(read_volume(dir.file(name)));
    }
    for (const char* name : {"one.nii.gz", "pair.hdr", "two.nii"}) {
        std::string head = testing::read_file(dir.file(name)).substr(0, 512);
        EXPECT_EQ(sniff_nifti(std::as_bytes(std::span(head)), head.size()),
                  name != std::string("one.nii.gz"))  // compressed: by extension only
            << name;
    }
}

// `volvis convert` must not write over either file of a pair, whichever one it was given.
TEST(Nifti, APairListsBothOfItsFiles) {
    ScratchDir dir;
    Spec spec;
    spec.file_type = NIFTI_FTYPE_NIFTI1_2;
    write_nifti<std::int16_t>(dir.file("pair.hdr"), spec);
    for (const char* name : {"pair.hdr", "pair.img"}) {
        SCOPED_TRACE(name);
        FileList files;
        read_volume(dir.file(name), {}, &files);
        std::sort(files.begin(), files.end());
        EXPECT_EQ(files, (FileList{dir.file("pair.hdr"), dir.file("pair.img")}));
    }
}

TEST(Nifti, AppliesScaling) {
    ScratchDir dir;
    Spec spec;
    spec.slope = 2.0;
    spec.intercept = -1000.0;
    write_nifti<std::int16_t>(dir.file("integer.nii"), spec);
    Volume v = read_volume(dir.file("integer.nii"));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    expect_voxels(v, 2.f, -1000.f);

    spec.slope = 0.25;
    write_nifti<std::int16_t>(dir.file("fraction.nii"), spec);
    v = read_volume(dir.file("fraction.nii"));
    EXPECT_EQ(v.type(), VoxelType::Float32);
    expect_voxels(v, 0.25f, -1000.f);

    spec.slope = 0.0;  // no scaling, whatever the intercept says
    write_nifti<std::int16_t>(dir.file("none.nii"), spec);
    v = read_volume(dir.file("none.nii"));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    expect_voxels(v);
}

TEST(Nifti, AppliesScalingToCompressedFiles) {
    ScratchDir dir;
    Spec spec;
    spec.slope = 0.25;
    spec.intercept = -1000.0;
    write_nifti<std::int16_t>(dir.file("fraction.nii.gz"), spec);
    Volume v = read_volume(dir.file("fraction.nii.gz"));
    EXPECT_EQ(v.type(), VoxelType::Float32);
    expect_voxels(v, 0.25f, -1000.f);
}

// A big-endian NIfTI-1 file of 2 x 2 x 2 voxels, written byte by byte after the
// standard: `voxels` are the values' bytes, most significant first.
std::string big_endian_nifti(std::int16_t datatype, std::int16_t bits, float slope,
                             const std::string& voxels) {
    std::string file(352, '\0');  // the 348-byte header and 4 bytes of no extensions
    auto put = [&](std::size_t at, auto value) {
        char bytes[sizeof value];
        std::memcpy(bytes, &value, sizeof value);
        std::reverse(bytes, bytes + sizeof value);
        std::memcpy(&file[at], bytes, sizeof value);
    };
    put(0, std::int32_t(348));
    const std::int16_t dims[8] = {3, 2, 2, 2, 1, 1, 1, 1};
    for (int i = 0; i < 8; ++i) put(40 + 2 * i, dims[i]);
    put(70, datatype);
    put(72, bits);
    for (int i = 0; i < 8; ++i) put(76 + 4 * i, 1.f);  // pixdim
    put(108, 352.f);                                   // vox_offset
    put(112, slope);
    std::memcpy(&file[344], "n+1", 4);
    return file + voxels;
}

TEST(Nifti, SwapsBigEndianVoxels) {
    ScratchDir dir;
    // int16 -300, 1, 258, 32767, -1, 0, 1000, -32768, kept as they are.
    const std::string int16s(
        "\xfe\xd4\x00\x01\x01\x02\x7f\xff\xff\xff\x00\x00\x03\xe8\x80\x00", 16);
    testing::write_file(dir.file("i16.nii"), big_endian_nifti(DT_INT16, 16, 0.f, int16s));
    Volume v = read_volume(dir.file("i16.nii"));
    ASSERT_EQ(v.type(), VoxelType::Int16);
    const float want16[] = {-300, 1, 258, 32767, -1, 0, 1000, -32768};
    for (int i = 0; i < 8; ++i)
        EXPECT_EQ(v.value(i % 2, i / 2 % 2, i / 4), want16[i]) << i;
    EXPECT_EQ(v.range().min, -32768.f);
    EXPECT_EQ(v.range().max, 32767.f);

    // int32 0, 1, 65536, -2, 16777216, 3, -65536, 7, halved into float32.
    std::string int32s;
    for (std::uint32_t value :
         {0u, 1u, 65536u, 0xfffffffeu, 16777216u, 3u, 0xffff0000u, 7u})
        for (int shift = 24; shift >= 0; shift -= 8) int32s += char(value >> shift);
    testing::write_file(dir.file("i32.nii"),
                        big_endian_nifti(DT_INT32, 32, 0.5f, int32s));
    v = read_volume(dir.file("i32.nii"));
    ASSERT_EQ(v.type(), VoxelType::Float32);
    const float want32[] = {0, 0.5f, 32768, -1, 8388608, 1.5f, -32768, 3.5f};
    for (int i = 0; i < 8; ++i)
        EXPECT_EQ(v.value(i % 2, i / 2 % 2, i / 4), want32[i]) << i;
    EXPECT_EQ(v.range().min, -32768.f);
    EXPECT_EQ(v.range().max, 8388608.f);
}

TEST(Nifti, ConvertsOtherRealTypesToFloat) {
    ScratchDir dir;
    Spec spec;
    spec.datatype = DT_INT32;
    write_nifti<std::int32_t>(dir.file("i32.nii"), spec);
    spec.datatype = DT_FLOAT64;
    spec.units = NIFTI_UNITS_MICRON;
    write_nifti<double>(dir.file("f64.nii"), spec);
    Volume v = read_volume(dir.file("i32.nii"));
    EXPECT_EQ(v.type(), VoxelType::Float32);
    expect_voxels(v);
    v = read_volume(dir.file("f64.nii"));
    EXPECT_EQ(v.type(), VoxelType::Float32);
    EXPECT_FLOAT_EQ(v.spacing().x, 0.0005f);  // micrometres become millimetres
}

TEST(Nifti, FourDimensionalFilesOpenTheirFirstVolume) {
    ScratchDir dir;
    Spec spec;
    spec.nt = 3;
    write_nifti<std::int16_t>(dir.file("series.nii"), spec);
    ::testing::internal::CaptureStderr();
    Volume v = read_volume(dir.file("series.nii"));
    std::string note = ::testing::internal::GetCapturedStderr();
    expect_voxels(v);  // volume 0, not volume 1 (100 more)
    EXPECT_NE(note.find("holds 3 volumes"), std::string::npos) << note;
}

TEST(Nifti, RefusesBadInput) {
    ScratchDir dir;
    write_nifti<std::int16_t>(dir.file("cut.nii"), Spec{});
    std::filesystem::resize_file(dir.file("cut.nii"), 352 + 20);
    expect_error(dir.file("cut.nii"),
                 "truncated or unreadable voxel data (48 bytes expected)");

    Spec large;  // enough voxels that cutting the compressed file leaves the header
    large.nx = large.ny = large.nz = 64;
    write_nifti<std::int16_t>(dir.file("cut.nii.gz"), large);
    std::filesystem::resize_file(dir.file("cut.nii.gz"),
                                 std::filesystem::file_size(dir.file("cut.nii.gz")) / 2);
    expect_error(dir.file("cut.nii.gz"),
                 "truncated or unreadable voxel data (524288 bytes expected)");

    Spec rgb;
    rgb.datatype = DT_RGB24;
    write_nifti<std::uint8_t>(dir.file("rgb.nii"), rgb);
    expect_error(dir.file("rgb.nii"), "unsupported voxel type RGB24");

    write_nifti<std::int16_t>(dir.file("bad.nii"), Spec{});
    std::string bytes = testing::read_file(dir.file("bad.nii"));
    const std::int16_t bad_rank = 9;  // dim[0] must be 1..7
    std::memcpy(bytes.data() + 40, &bad_rank, sizeof bad_rank);
    testing::write_file(dir.file("bad.nii"), bytes);
    expect_error(dir.file("bad.nii"), "not a valid NIfTI or Analyze header");

    testing::write_file(dir.file("short.nii"), "n+1");
    expect_error(dir.file("short.nii"), "not a valid NIfTI or Analyze header");
    expect_error(dir.file("missing.nii"), "no such file");
}

}  // namespace
}  // namespace volvis::io
