#include "volvis/volume/volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "volvis/util/error.h"

namespace volvis {
namespace {

TEST(Volume, LayoutIsXFastest) {
    Volume v({3, 4, 5}, VoxelType::UInt16);
    EXPECT_EQ(v.voxel_count(), 60u);
    EXPECT_EQ(v.byte_size(), 120u);
    EXPECT_EQ(v.index(1, 2, 3), 1u + 3u * (2u + 4u * 3u));
    v.data<std::uint16_t>()[v.index(2, 3, 4)] = 700;
    EXPECT_EQ(v.value(2, 3, 4), 700.f);
}

TEST(Volume, RangeIgnoresNaN) {
    Volume v({2, 2, 1}, VoxelType::Float32);
    float* d = v.data<float>();
    d[0] = -3.f;
    d[1] = std::numeric_limits<float>::quiet_NaN();
    d[2] = 7.f;
    d[3] = 1.f;
    v.update_range();
    EXPECT_EQ(v.range().min, -3.f);
    EXPECT_EQ(v.range().max, 7.f);
}

// The integer types' extremes, wherever they lie, across chunks added one by one.
TEST(Volume, RangeOfIntegerVoxelsIsTheirExtremes) {
    Volume v({37, 5, 3}, VoxelType::Int16);
    std::int16_t* d = v.data<std::int16_t>();
    for (std::size_t i = 0; i < v.voxel_count(); ++i) d[i] = std::int16_t(i % 100);
    d[v.index(36, 4, 2)] = -32768;  // the last voxel
    d[v.index(0, 0, 0)] = 32767;    // the first
    v.update_range();
    EXPECT_EQ(v.range().min, -32768.f);
    EXPECT_EQ(v.range().max, 32767.f);

    Volume u({300, 1, 1}, VoxelType::UInt16);
    std::uint16_t* e = u.data<std::uint16_t>();
    for (int i = 0; i < 300; ++i) e[i] = std::uint16_t(1000 + i);
    e[173] = 65535;
    ValueRangeAccumulator range;
    const std::span<const std::byte> bytes = u.bytes();
    range.add(bytes.subspan(0, 200), VoxelType::UInt16);
    range.add(bytes.subspan(200, 0), VoxelType::UInt16);  // empty: no change
    range.add(bytes.subspan(200), VoxelType::UInt16);
    EXPECT_EQ(range.range().min, 1000.f);
    EXPECT_EQ(range.range().max, 65535.f);
}

TEST(Volume, RejectsBadDimensionsAndSpacing) {
    EXPECT_THROW(Volume({0, 1, 1}, VoxelType::UInt8), Error);
    EXPECT_THROW(Volume({-4, 1, 1}, VoxelType::UInt8), Error);
    EXPECT_THROW(checked_volume_bytes("f", 1 << 30, 1 << 30, 1 << 30, VoxelType::Float32),
                 Error);
    EXPECT_EQ(checked_volume_bytes("f", 256, 256, 113, VoxelType::Int16),
              256u * 256u * 113u * 2u);
    Volume v({1, 1, 1}, VoxelType::UInt8);
    EXPECT_THROW(v.set_spacing({1.f, 0.f, 1.f}), Error);
    EXPECT_THROW(v.set_spacing({1.f, std::nanf(""), 1.f}), Error);
}

TEST(Volume, WrapsExternalVoxelsWithoutCopying) {
    auto storage = std::make_shared<std::vector<std::int16_t>>(2 * 3 * 4);
    for (std::size_t i = 0; i < storage->size(); ++i) (*storage)[i] = std::int16_t(i - 5);
    std::weak_ptr<std::vector<std::int16_t>> alive = storage;
    std::span<std::byte> bytes = std::as_writable_bytes(std::span(*storage));
    Volume v({2, 3, 4}, VoxelType::Int16, {1.f, 2.f, 3.f}, bytes, storage);
    storage.reset();  // the volume keeps it alive
    ASSERT_FALSE(alive.expired());
    EXPECT_TRUE(v.external());
    EXPECT_EQ(v.bytes().data(), bytes.data());
    EXPECT_EQ(v.value(1, 2, 3), float(v.index(1, 2, 3)) - 5.f);
    EXPECT_EQ(v.spacing().y, 2.f);
    v.update_range();
    EXPECT_EQ(v.range().min, -5.f);
    EXPECT_EQ(v.range().max, 18.f);

    Volume moved = std::move(v);
    EXPECT_TRUE(moved.external());
    EXPECT_EQ(moved.bytes().data(), bytes.data());
    EXPECT_TRUE(v.empty());  // a moved-from volume is empty

    Volume copy = moved;
    EXPECT_FALSE(copy.external());
    EXPECT_NE(copy.bytes().data(), bytes.data());
    EXPECT_EQ(copy.value(1, 2, 3), moved.value(1, 2, 3));
    EXPECT_EQ(copy.range().max, 18.f);

    moved = Volume();
    EXPECT_TRUE(alive.expired());
}

TEST(Volume, OwnVoxelsMoveAndCopy) {
    Volume v({4, 4, 4}, VoxelType::UInt8);
    v.data<std::uint8_t>()[5] = 9;
    const std::byte* data = v.bytes().data();
    Volume moved(std::move(v));
    EXPECT_EQ(moved.bytes().data(), data);
    Volume assigned;
    assigned = std::move(moved);
    EXPECT_EQ(assigned.bytes().data(), data);
    EXPECT_FALSE(assigned.external());
    Volume copy;
    copy = assigned;
    EXPECT_NE(copy.bytes().data(), data);
    EXPECT_EQ(copy.value(1, 1, 0), 9.f);
    EXPECT_EQ(copy.byte_size(), 64u);
}

TEST(Volume, RejectsExternalVoxelsOfTheWrongSize) {
    auto storage = std::make_shared<std::vector<std::byte>>(23);
    EXPECT_THROW(Volume({2, 3, 4}, VoxelType::UInt8, {1.f, 1.f, 1.f}, *storage, storage),
                 Error);
    EXPECT_THROW(Volume({2, 3, 4}, VoxelType::UInt8, {1.f, 1.f, 1.f},
                        std::span(*storage).first(24 - 1), nullptr),
                 Error);
    storage->resize(24);
    EXPECT_THROW(Volume({2, 3, 4}, VoxelType::UInt8, {1.f, 1.f, 1.f}, *storage, nullptr),
                 Error);
    EXPECT_THROW(Volume({2, 3, 4}, VoxelType::UInt8, {0.f, 1.f, 1.f}, *storage, storage),
                 Error);
    EXPECT_NO_THROW(
        Volume({2, 3, 4}, VoxelType::UInt8, {1.f, 1.f, 1.f}, *storage, storage));
}

TEST(VoxelType, ParsesNamesAndAliases) {
    EXPECT_EQ(parse_voxel_type("uchar"), VoxelType::UInt8);
    EXPECT_EQ(parse_voxel_type("int16"), VoxelType::Int16);
    EXPECT_EQ(parse_voxel_type("float"), VoxelType::Float32);
    EXPECT_THROW(parse_voxel_type("complex"), Error);
    EXPECT_EQ(voxel_size(VoxelType::UInt16), 2u);
}

}  // namespace
}  // namespace volvis
