#include "volvis/io/raw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"

namespace volvis::io {
namespace {

using testing::read_file;
using testing::ScratchDir;
using testing::write_file;
using testing::classic::be16;
using testing::classic::error_of;
using testing::classic::expect_same_voxels;
using testing::classic::known_volume;
using testing::classic::le16;
using testing::classic::names_file_and_problem;

ReadOptions layout(Vec3i dims, VoxelType type, ByteOrder order = ByteOrder::Little,
                   std::uint64_t header_bytes = 0) {
    RawLayout raw;
    raw.dims = dims;
    raw.type = type;
    raw.byte_order = order;
    raw.header_bytes = header_bytes;
    raw.spacing = {1.f, 2.f, 3.f};
    ReadOptions options;
    options.raw = raw;
    return options;
}

TEST(Raw, ReadsBigEndianAfterAHeader) {
    ScratchDir dir;
    std::string path = dir.file("v.bin");
    write_file(path, "HDR" + be16({1, 2, 3, 4, 5, 0x8000}));
    Volume v = read_volume(path, layout({3, 2, 1}, VoxelType::Int16, ByteOrder::Big, 3));
    EXPECT_EQ(v.dims(), Vec3i(3, 2, 1));
    EXPECT_EQ(v.spacing(), Vec3f(1.f, 2.f, 3.f));
    EXPECT_EQ(v.value(1, 0, 0), 2.f);
    EXPECT_EQ(v.value(2, 1, 0), -32768.f);
}

TEST(Raw, ReadsBigEndianVolumesOfSeveralChunks) {
    // 1024 x 1024 x 5 float32 voxels, 20 MiB: several read chunks and a part of one.
    // Voxel i holds i / 16 - 1000, except the lowest at the very end and the highest in
    // the middle of the second chunk; a NaN and an infinity stay out of the range.
    const Vec3i dims{1024, 1024, 5};
    const std::size_t count = std::size_t(dims.x) * dims.y * dims.z;
    auto value = [&](std::size_t i) {
        if (i == count - 1) return -5000.f;
        if (i == 1536 * 1024) return 1e6f;
        if (i == 7) return NAN;
        if (i == 8) return INFINITY;
        return float(i) / 16 - 1000;
    };
    std::string bytes(count * 4, '\0');
    for (std::size_t i = 0; i < count; ++i) {
        std::uint32_t bits;
        float f = value(i);
        std::memcpy(&bits, &f, 4);
        for (int b = 0; b < 4; ++b) bytes[4 * i + b] = char(bits >> (24 - 8 * b));
    }
    ScratchDir dir;
    write_file(dir.file("big.raw"), bytes);
    Volume v = read_volume(dir.file("big.raw"),
                           layout(dims, VoxelType::Float32, ByteOrder::Big));
    for (std::size_t i :
         {std::size_t(0), std::size_t(1) << 20, (std::size_t(1) << 20) + 1,
          std::size_t(1536 * 1024), count / 2, count - 2, count - 1})
        EXPECT_EQ(v.data<float>()[i], value(i)) << i;
    EXPECT_TRUE(std::isnan(v.data<float>()[7]));
    EXPECT_EQ(v.range().min, -5000.f);
    EXPECT_EQ(v.range().max, 1e6f);
}

TEST(Raw, ReadsLittleEndianUint16) {
    ScratchDir dir;
    std::string path = dir.file("v.raw");
    write_file(path, le16({1, 2, 3, 40000}));
    Volume v = read_volume(path, layout({2, 1, 2}, VoxelType::UInt16));
    EXPECT_EQ(v.value(1, 0, 1), 40000.f);
    EXPECT_EQ(v.range().min, 1.f);
}

TEST(Raw, WritesLittleEndianVoxelsAndAVoreenHeader) {
    ScratchDir dir;
    Volume v({2, 1, 1}, VoxelType::UInt16, {0.5f, 1.f, 2.f});
    v.data<std::uint16_t>()[1] = 0x0102;
    write_raw(v, dir.file("out.raw"), {});
    EXPECT_EQ(read_file(dir.file("out.raw")), le16({0, 0x0102}));
    EXPECT_EQ(read_file(dir.file("out.dat")),
              "ObjectFileName: out.raw\nResolution:     2 1 1\nSliceThickness: 0.5 1 2\n"
              "Format:         USHORT\nObjectModel:    I\n");
}

TEST(Raw, RoundTripsEveryTypeThroughItsHeader) {
    for (VoxelType type :
         {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32}) {
        SCOPED_TRACE(std::string(to_string(type)));
        ScratchDir dir;
        Volume original = known_volume(type, {0.1f, 0.7f, 3.3f});
        write_volume(original, dir.file("r.raw"));
        Volume back = read_volume(dir.file("r.dat"));
        EXPECT_EQ(back.type(), type);
        expect_same_voxels(back, original);
        ReadOptions raw = layout(original.dims(), type);
        raw.raw->spacing = original.spacing();
        expect_same_voxels(read_volume(dir.file("r.raw"), raw), original);
    }
}

TEST(Raw, WillNotReplaceAnotherFormatsDatFile) {
    ScratchDir dir;
    std::string tuwien = le16({1, 1, 1, 7});
    write_file(dir.file("x.dat"), tuwien);
    std::string path = dir.file("x.raw");
    EXPECT_TRUE(names_file_and_problem(
        error_of([&] { write_raw(known_volume(VoxelType::UInt8), path, {}); }), path,
        "not a Voreen header"));
    EXPECT_EQ(read_file(dir.file("x.dat")), tuwien);
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Raw, ReplacesItsOwnHeader) {
    ScratchDir dir;
    write_raw(known_volume(VoxelType::UInt8), dir.file("x.raw"), {});
    Volume second = known_volume(VoxelType::Int16);
    write_raw(second, dir.file("x.raw"), {});
    expect_same_voxels(read_volume(dir.file("x.dat")), second);
}

TEST(Raw, SizeMustMatchTheLayout) {
    ScratchDir dir;
    std::string path = dir.file("v.raw");
    write_file(path, std::string(11, '\0'));
    EXPECT_TRUE(names_file_and_problem(
        error_of([&] {
            read_volume(path, layout({3, 2, 1}, VoxelType::UInt16));
        }),
        path,
        "truncated: 3x2x1 uint16 voxels need 12 bytes after the 0-byte header, the file "
        "has 11"));
    EXPECT_TRUE(names_file_and_problem(
        error_of([&] {
            read_volume(path, layout({5, 2, 1}, VoxelType::UInt8));
        }),
        path, "need 10 bytes after the 0-byte header, the file has 11"));
    EXPECT_TRUE(names_file_and_problem(
        error_of([&] {
            read_volume(path, layout({1, 1, 1}, VoxelType::UInt8, {}, 20));
        }),
        path, "shorter than the 20-byte header"));
    EXPECT_TRUE(
        names_file_and_problem(error_of([&] {
                                   read_volume(path, layout({0, 1, 1}, VoxelType::UInt8));
                               }),
                               path, "must all be positive"));
}

TEST(Raw, WithoutALayoutSaysHowToGiveOne) {
    ScratchDir dir;
    std::string path = dir.file("v.raw");
    write_file(path, "abcd");
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path); }), path,
                                       "give its layout with --raw-dims and --raw-type"));
}

TEST(Raw, RefusesAVolumeOverTheMemoryBudget) {
    ScratchDir dir;
    std::string path = dir.file("v.raw");
    write_file(path, std::string(64, '\0'));
    ReadOptions options = layout({4, 4, 4}, VoxelType::UInt8);
    options.max_memory = 63;
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path, options); }),
                                       path, "memory budget"));
}

}  // namespace
}  // namespace volvis::io
