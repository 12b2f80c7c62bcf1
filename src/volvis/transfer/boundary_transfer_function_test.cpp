#include "volvis/transfer/boundary_transfer_function.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "volvis/util/error.h"
#include "volvis/volume/ct_phantom.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

// Two nested balls blurred by a Gaussian of `sigma` voxels: 200 inside radius 10, 100 out
// to radius 20, 0 beyond, a field whose boundaries (50 at r = 20, 150 at r = 10) and
// profile are what the method assumes.
Volume nested_balls(float sigma) {
    const int n = 64;
    Volume volume({n, n, n}, VoxelType::Float32);
    float* out = volume.data<float>();
    const float c = float(n - 1) / 2.f;
    auto step = [sigma](float r, float radius) {  // 1 inside, 0 outside
        return 0.5f * std::erfc((r - radius) / (sigma * std::sqrt(2.f)));
    };
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                float r = length(Vec3f(float(x), float(y), float(z)) - Vec3f(c, c, c));
                out[volume.index(x, y, z)] =
                    100.f * step(r, 20.f) + 100.f * step(r, 10.f);
            }
    volume.update_range();
    return volume;
}

// The opacity at value v, from the analysis's nearest bin.
float opacity_at(const BoundaryAnalysis& a, float v) {
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < a.value.size(); ++i)
        if (std::abs(a.value[i] - v) < std::abs(a.value[nearest] - v)) nearest = i;
    return a.opacity[nearest];
}

// Whether some boundary found lies within `tolerance` of `value`.
::testing::AssertionResult has_boundary_near(const BoundaryAnalysis& a, float value,
                                             float tolerance) {
    std::string found;
    for (float b : a.boundaries) {
        if (std::abs(b - value) <= tolerance) return ::testing::AssertionSuccess();
        found += str_cat(" ", b);
    }
    return ::testing::AssertionFailure()
           << "no boundary within " << tolerance << " of " << value << "; found" << found;
}

TEST(HistogramVolume, MeasuresTheDerivativesOfARamp) {
    // f = 3x: the gradient is 3 and the second derivative 0 wherever the smoothing sees
    // no border (x from 3 to 28).
    const int n = 32;
    Volume ramp({n, n, n}, VoxelType::Float32);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) ramp.data<float>()[ramp.index(x, y, z)] = 3.f * x;
    ramp.update_range();
    HistogramVolume histogram(ramp, 93, 64, 65);  // value bins one voxel wide
    std::uint64_t total = 0;
    for (int v = 0; v < histogram.value_bins(); ++v) total += histogram.count(v);
    EXPECT_EQ(total, std::uint64_t(n - 2) * (n - 2) * (n - 2));  // the border is left out
    const float g_bin = histogram.gradients().range().max / 64.f;
    const float h_bin = 2.f * histogram.second_derivatives().range().max / 65.f;
    for (int x = 4; x < 28; ++x) {
        const int v = histogram.values().bin_of(3.f * x);
        SCOPED_TRACE(x);
        EXPECT_NEAR(histogram.mean_gradient(v), 3.f, g_bin);
        EXPECT_NEAR(histogram.mean_second_derivative(v), 0.f, 0.5f * h_bin);
    }
}

TEST(HistogramVolume, CountsNothingWithoutAnInterior) {
    Volume thin({2, 8, 8}, VoxelType::UInt8);
    thin.data<std::uint8_t>()[5] = 9;
    thin.update_range();
    HistogramVolume histogram(thin);
    for (int v = 0; v < histogram.value_bins(); ++v) EXPECT_EQ(histogram.count(v), 0u);
    EXPECT_THROW(HistogramVolume(thin, 16, 16, 16), Error);  // an even count
}

TEST(BoundaryTransferFunction, IsTransparentWithoutBoundaries) {
    Volume constant({8, 8, 8}, VoxelType::UInt16);
    std::fill_n(constant.data<std::uint16_t>(), constant.voxel_count(), 4000);
    constant.update_range();
    Volume thin({2, 8, 8}, VoxelType::UInt8);
    thin.data<std::uint8_t>()[5] = 9;
    thin.update_range();
    for (const Volume* volume : {&constant, &thin}) {
        const BoundaryAnalysis a = analyze_boundaries(*volume);
        EXPECT_TRUE(a.boundaries.empty());
        const TransferFunction1D tf = boundary_transfer_function(a);
        for (const ControlPoint& p : tf.points()) EXPECT_EQ(p.color.a, 0.f);
        EXPECT_TRUE(boundary_transfer_function_2d(a).empty());
    }
}

TEST(BoundaryTransferFunction, FindsTheBoundariesOfBlurredBalls) {
    const BoundaryAnalysis a = analyze_boundaries(nested_balls(1.5f));
    // The blur measured is the balls' and the smoothing's (variance 1): sqrt(1.5^2 + 1).
    EXPECT_NEAR(a.sigma, std::sqrt(1.5f * 1.5f + 1.f), 0.15f);
    ASSERT_EQ(a.boundaries.size(), 2u);
    EXPECT_TRUE(has_boundary_near(a, 50.f, 3.f));
    EXPECT_TRUE(has_boundary_near(a, 150.f, 3.f));
    for (float material : {0.f, 100.f, 200.f}) {
        SCOPED_TRACE(material);
        EXPECT_LT(opacity_at(a, material), 0.05f * 0.5f);
    }
    // The 1D function is the opacity; the 2D one has a widget on each boundary.
    const TransferFunction1D tf = boundary_transfer_function(a);
    for (float b : a.boundaries) EXPECT_NEAR(tf.evaluate(b).a, opacity_at(a, b), 1e-6f);
    EXPECT_GT(tf.evaluate(a.boundaries[0]).a, 0.4f);
    EXPECT_EQ(tf.evaluate(100.f).a, opacity_at(a, 100.f));
    const TransferFunction2D tf2d = boundary_transfer_function_2d(a);
    ASSERT_EQ(tf2d.widgets().size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {  // each covers its boundary's extent
        const TriangleWidget& w = tf2d.widgets()[i];
        EXPECT_EQ(w.base, a.boundaries[i]);
        EXPECT_LE(w.base - w.radius, a.boundary_extents[i].min + 1e-3f);
        EXPECT_GE(w.base + w.radius, a.boundary_extents[i].max - 1e-3f);
    }
}

TEST(BoundaryTransferFunction, FindsTheLayersOfTheCtPhantom) {
    // ct_phantom.cpp's materials in 8 bits, with the noise's mean (0.01 of full scale)
    // added: air 2.55, fluid 79.05, soft tissue 91.8, brain 109.7, bone 219.3.
    const BoundaryAnalysis a = analyze_boundaries(make_ct_like(128));
    EXPECT_TRUE(has_boundary_near(a, 0.5f * (2.55f + 91.8f), 4.f));  // air | skin
    // Skin | skull at 155.6 and skull | brain at 164.5, two voxels apart: one boundary.
    EXPECT_TRUE(has_boundary_near(a, 160.f, 8.f));
    for (float material : {2.55f, 109.7f, 219.3f}) {
        SCOPED_TRACE(material);
        EXPECT_LT(opacity_at(a, material), 0.05f * 0.5f);
    }
}

}  // namespace
}  // namespace volvis
