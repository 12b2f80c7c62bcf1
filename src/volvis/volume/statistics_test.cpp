#include "volvis/volume/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "volvis/util/error.h"

namespace volvis {
namespace {

Volume volume_of(std::initializer_list<float> values) {
    Volume v({int(values.size()), 1, 1}, VoxelType::Float32);
    std::copy(values.begin(), values.end(), v.data<float>());
    v.update_range();
    return v;
}

TEST(Statistics, MeanSkipsNaN) {
    EXPECT_DOUBLE_EQ(mean_value(volume_of({1.f, 2.f, std::nanf(""), 6.f})), 3.0);
    EXPECT_DOUBLE_EQ(mean_value(volume_of({std::nanf("")})), 0.0);
    Volume bytes({2, 2, 1}, VoxelType::UInt8);
    bytes.data<std::uint8_t>()[3] = 255;
    EXPECT_DOUBLE_EQ(mean_value(bytes), 63.75);
}

TEST(Histogram1D, CountsValuesIntoEqualBins) {
    // Range 0..8 in 4 bins of width 2: [0,2) [2,4) [4,6) [6,8], the maximum in the last.
    Histogram1D h = Histogram1D::of(volume_of({0.f, 1.9f, 2.f, 5.f, 6.f, 8.f, 8.f}), 4);
    ASSERT_EQ(h.bin_count(), 4);
    EXPECT_EQ(h.count(0), 2u);
    EXPECT_EQ(h.count(1), 1u);
    EXPECT_EQ(h.count(2), 1u);
    EXPECT_EQ(h.count(3), 3u);
    EXPECT_EQ(h.total(), 7u);
    EXPECT_EQ(h.max_count(), 3u);
    EXPECT_EQ(h.lower(0), 0.f);
    EXPECT_EQ(h.lower(1), 2.f);
    EXPECT_EQ(h.lower(4), 8.f);
    EXPECT_EQ(h.center(2), 5.f);
}

TEST(Histogram1D, MapsValuesToBins) {
    Histogram1D h(10, {-1.f, 1.f});
    EXPECT_EQ(h.bin_of(-1.f), 0);
    EXPECT_EQ(h.bin_of(-0.79f), 1);
    EXPECT_EQ(h.bin_of(0.f), 5);
    EXPECT_EQ(h.bin_of(1.f), 9);
    EXPECT_EQ(h.bin_of(1.01f), -1);
    EXPECT_EQ(h.bin_of(-2.f), -1);
    EXPECT_EQ(h.bin_of(std::nanf("")), -1);
    h.add(5.f);
    h.add(std::nanf(""));
    EXPECT_EQ(h.total(), 0u);
}

TEST(Histogram1D, AConstantVolumeFillsTheFirstBin) {
    Histogram1D h = Histogram1D::of(volume_of({3.f, 3.f, 3.f}), 16);
    EXPECT_EQ(h.count(0), 3u);
    EXPECT_EQ(h.total(), 3u);
}

TEST(Histogram1D, CountsIntegerVoxels) {
    Volume v({3, 1, 1}, VoxelType::Int16);
    v.data<std::int16_t>()[0] = -100;
    v.data<std::int16_t>()[2] = 100;
    v.update_range();
    Histogram1D h = Histogram1D::of(v, 2);
    EXPECT_EQ(h.count(0), 1u);
    EXPECT_EQ(h.count(1), 2u);  // 0 is the lower edge of the second bin
}

TEST(Histogram1D, RejectsBadArguments) {
    EXPECT_THROW(Histogram1D(0, {0.f, 1.f}), Error);
    EXPECT_THROW(Histogram1D(4, {1.f, 0.f}), Error);
    EXPECT_THROW(Histogram1D(4, {0.f, INFINITY}), Error);
}

}  // namespace
}  // namespace volvis
