#include "volvis/viewer/joint_histogram.h"

#include <gtest/gtest.h>

namespace volvis::viewer {
namespace {

// A ramp along x, 0..3 in steps of 1: every gradient is 1 except at the one-sided ends,
// where it is 1 as well, so all voxels share one gradient bin.
Volume ramp() {
    Volume volume({4, 2, 2}, VoxelType::Float32);
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x)
                volume.data<float>()[volume.index(x, y, z)] = float(x);
    volume.update_range();
    return volume;
}

TEST(JointHistogram, CountsEachVoxelByValueAndGradient) {
    Volume volume = ramp();
    GradientField gradients(volume);
    JointHistogram histogram(volume, gradients, 4, 2);
    EXPECT_EQ(histogram.value_bins(), 4);
    EXPECT_EQ(histogram.gradient_bins(), 2);
    EXPECT_FLOAT_EQ(histogram.max_gradient(), 1.f);
    std::uint64_t total = 0;
    for (int v = 0; v < 4; ++v) {
        // The largest gradient lands in the top bin, as Histogram1D puts range.max last.
        EXPECT_EQ(histogram.count(v, 1), 4u);
        EXPECT_EQ(histogram.count(v, 0), 0u);
        for (int g = 0; g < 2; ++g) total += histogram.count(v, g);
    }
    EXPECT_EQ(total, volume.voxel_count());
    EXPECT_FLOAT_EQ(histogram.log_density(0, 1), 1.f);
    EXPECT_FLOAT_EQ(histogram.log_density(0, 0), 0.f);
}

TEST(JointHistogram, LogDensityCompressesLargeCounts) {
    Volume volume({10, 1, 1}, VoxelType::Float32);
    volume.data<float>()[9] = 1.f;  // nine voxels at 0, one at 1
    volume.update_range();
    GradientField gradients(volume);
    JointHistogram histogram(volume, gradients, 2, 1);
    EXPECT_EQ(histogram.count(0, 0), 9u);
    EXPECT_NEAR(histogram.log_density(1, 0), std::log(2.0) / std::log(10.0), 1e-6);
}

}  // namespace
}  // namespace volvis::viewer
