#include "volvis/volume/volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

TEST(VoxelType, ParsesNamesAndAliases) {
    EXPECT_EQ(parse_voxel_type("uchar"), VoxelType::UInt8);
    EXPECT_EQ(parse_voxel_type("int16"), VoxelType::Int16);
    EXPECT_EQ(parse_voxel_type("float"), VoxelType::Float32);
    EXPECT_THROW(parse_voxel_type("complex"), Error);
    EXPECT_EQ(voxel_size(VoxelType::UInt16), 2u);
}

}  // namespace
}  // namespace volvis
