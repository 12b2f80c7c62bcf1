#include "volvis/volume/ct_phantom.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

constexpr int kN = 64;

// Position in [-1, 1]^3 of voxel i, as make_ct_like places it.
float coordinate(int i) { return -1.f + 2.f * float(i) / float(kN - 1); }

// The brain (0.42 of full scale) fills the block of voxels 26..37 in x and y and 19..26
// in z, below the ventricles and far from the skull, so the noise there has its full
// amplitude and nothing clamps it.
constexpr int kBrainLo = 26, kBrainHi = 38, kBrainZLo = 19, kBrainZHi = 27;

TEST(CtLikeNoisy, LeavesTheAirAsItIs) {
    const Volume plain = make_ct_like(kN),
                 noisy = *make_builtin("builtin:ct-like-noisy:64");
    EXPECT_EQ(noisy.dims(), Vec3i(kN, kN, kN));
    EXPECT_EQ(noisy.type(), VoxelType::UInt8);
    for (int z : {0, kN - 1})
        for (int y : {0, kN - 1})
            for (int x = 0; x < kN; ++x) {
                ASSERT_EQ(ct_like({coordinate(x), coordinate(y), coordinate(z)}), 0.f);
                ASSERT_EQ(noisy.value(x, y, z), plain.value(x, y, z));
            }
}

TEST(CtLikeNoisy, AddsZeroMeanUniformNoiseOfTheStatedAmplitudeInsideTheBody) {
    const Volume noisy = make_ct_like(kN, kN > 256, kCtLikeBodyNoise);
    const float amplitude = kCtLikeBodyNoise * 255.f;
    double sum = 0, sum_squares = 0;
    float lo = 255.f, hi = 0.f;
    int count = 0;
    for (int z = kBrainZLo; z < kBrainZHi; ++z)
        for (int y = kBrainLo; y < kBrainHi; ++y)
            for (int x = kBrainLo; x < kBrainHi; ++x) {
                // The field without any noise is the truth; the mild noise of every
                // ct-like volume adds 0..2% of full scale on top.
                const float truth =
                    ct_like({coordinate(x), coordinate(y), coordinate(z)}) * 255.f;
                ASSERT_NEAR(truth, 0.42f * 255.f, 0.5f);
                const double d = noisy.value(x, y, z) - truth - 0.01 * 255.0;
                sum += d, sum_squares += d * d, ++count;
                lo = std::min(lo, noisy.value(x, y, z));
                hi = std::max(hi, noisy.value(x, y, z));
            }
    const double mean = sum / count,
                 deviation = std::sqrt(sum_squares / count - mean * mean);
    // Uniform in +-a: mean 0 and standard deviation a / sqrt(3), here over 1152 voxels.
    EXPECT_NEAR(mean, 0.0, 4.0);
    EXPECT_NEAR(deviation, amplitude / std::sqrt(3.f), 2.0);
    // The block's range is nearly the whole +-a, where the plain volume's is 2%.
    EXPECT_GT(hi - lo, 1.8f * amplitude);
}

}  // namespace
}  // namespace volvis
