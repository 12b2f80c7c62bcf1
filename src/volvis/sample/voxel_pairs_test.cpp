#include "volvis/sample/voxel_pairs.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "volvis/util/error.h"

namespace volvis {
namespace {

template <typename T>
VoxelPair<T> word(const VoxelPairs& pairs, std::size_t i) {
    VoxelPair<T> w;
    std::memcpy(&w, pairs.words<T>() + i, sizeof w);
    return w;
}

// Word i holds voxel i in its low half and the voxel one slice above in its high half,
// signed voxels as their bits; the last slice's words repeat their voxel.
TEST(VoxelPairs, HoldEachVoxelBesideTheOneAboveIt) {
    const Vec3i dims{3, 2, 4};
    Volume v(dims, VoxelType::Int16);
    for (std::size_t i = 0; i < v.voxel_count(); ++i)
        v.data<std::int16_t>()[i] = std::int16_t(int(i) * 1000 - 12000);
    const VoxelPairs pairs(v);
    EXPECT_EQ(pairs.bytes(), 2 * v.bytes().size());
    const std::size_t slice = 6;
    for (std::size_t i = 0; i < v.voxel_count(); ++i) {
        const std::uint32_t w = word<std::int16_t>(pairs, i);
        const std::size_t above = i + slice < v.voxel_count() ? i + slice : i;
        EXPECT_EQ(std::int16_t(w & 0xffff), v.data<std::int16_t>()[i]) << i;
        EXPECT_EQ(std::int16_t(w >> 16), v.data<std::int16_t>()[above]) << i;
    }

    Volume bytes(dims, VoxelType::UInt8);
    for (std::size_t i = 0; i < bytes.voxel_count(); ++i)
        bytes.data<std::uint8_t>()[i] = std::uint8_t(255 - 10 * i);
    const VoxelPairs byte_pairs(bytes);
    EXPECT_EQ(byte_pairs.bytes(), 2 * bytes.bytes().size());
    EXPECT_EQ(word<std::uint8_t>(byte_pairs, 1), 245 | (185 << 8));
    EXPECT_EQ(word<std::uint8_t>(byte_pairs, 23), 25 | (25 << 8));
}

TEST(VoxelPairs, AreForIntegerVoxelsWithCellsAlongXAndZ) {
    EXPECT_TRUE(VoxelPairs::possible_for(Volume(Vec3i{2, 1, 2}, VoxelType::UInt8)));
    EXPECT_TRUE(VoxelPairs::possible_for(Volume(Vec3i{2, 2, 2}, VoxelType::UInt16)));
    EXPECT_FALSE(VoxelPairs::possible_for(Volume(Vec3i{2, 2, 2}, VoxelType::Float32)));
    EXPECT_FALSE(VoxelPairs::possible_for(Volume(Vec3i{1, 2, 2}, VoxelType::UInt8)));
    EXPECT_FALSE(VoxelPairs::possible_for(Volume(Vec3i{2, 2, 1}, VoxelType::Int16)));
    EXPECT_THROW(VoxelPairs(Volume(Vec3i{2, 2, 1}, VoxelType::UInt8)), Error);
}

}  // namespace
}  // namespace volvis
