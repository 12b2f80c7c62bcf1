#include "volvis/volume/phantoms.h"

#include <gtest/gtest.h>

#include <cmath>

#include "volvis/util/error.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis {
namespace {

TEST(MarschnerLobb, MatchesFormulaAtSamplePoints) {
    // rho(x,y,z) = (1 - sin(pi z/2) + a (1 + cos(2 pi fM cos(pi r / 2)))) / (2 (1 + a)).
    EXPECT_NEAR(marschner_lobb({0, 0, 0}), (1 + 0.25 * 2) / 2.5, 1e-6);
    EXPECT_NEAR(marschner_lobb({0, 0, 1}), (0.25 * 2) / 2.5, 1e-6);
    EXPECT_NEAR(marschner_lobb({0, 0, -1}), (2 + 0.25 * 2) / 2.5, 1e-6);
    // r = 1: cos(pi/2) = 0, so cos(0) = 1.
    EXPECT_NEAR(marschner_lobb({1, 0, 0}), (1 + 0.5) / 2.5, 1e-6);
    double r = std::sqrt(0.3 * 0.3 + 0.4 * 0.4), pi = 3.14159265358979;
    double expected = (1 - std::sin(pi * 0.2 / 2) +
                       0.25 * (1 + std::cos(2 * pi * 6 * std::cos(pi * r / 2)))) /
                      2.5;
    EXPECT_NEAR(marschner_lobb({0.3f, 0.4f, 0.2f}), expected, 1e-5);
}

// Central differences of the formula in double precision around the point.
TEST(MarschnerLobb, GradientIsTheDerivativeOfTheSignal) {
    for (Vec3f p : {Vec3f{0.3f, 0.4f, 0.2f}, Vec3f{-0.7f, 0.1f, -0.5f},
                    Vec3f{0.05f, -0.02f, 0.9f}, Vec3f{0.f, 0.f, 0.3f}}) {
        const Vec3f g = marschner_lobb_gradient(p);
        for (int axis = 0; axis < 3; ++axis) {
            const float h = 1e-3f;
            Vec3f lo = p, hi = p;
            lo[axis] -= h, hi[axis] += h;
            const double difference =
                (double(marschner_lobb(hi)) - double(marschner_lobb(lo))) / (2.0 * h);
            EXPECT_NEAR(g[axis], difference, 2e-2) << p.x << " " << p.y << " " << p.z;
        }
    }
}

TEST(MarschnerLobb, VolumeSamplesTheSignalOnTheGrid) {
    Volume v = make_marschner_lobb();
    ASSERT_EQ(v.dims(), Vec3i(41, 41, 41));
    EXPECT_EQ(v.type(), VoxelType::Float32);
    // Voxel 20 is the centre, voxel 0 is -1 and voxel 40 is +1.
    EXPECT_FLOAT_EQ(v.value(20, 20, 20), marschner_lobb({0, 0, 0}));
    EXPECT_FLOAT_EQ(v.value(0, 40, 10), marschner_lobb({-1, 1, -0.5f}));
    EXPECT_GE(v.range().min, 0.f);
    EXPECT_LE(v.range().max, 1.f);
}

TEST(Sphere, HoldsDistanceFromCentreInVoxels) {
    Volume v = make_sphere(33);
    EXPECT_NEAR(v.value(16, 16, 16), 0.f, 1e-6);
    EXPECT_NEAR(v.value(16 + 10, 16, 16), 10.f, 1e-5);
    EXPECT_NEAR(v.value(16 + 3, 16 + 4, 16), 5.f, 1e-5);
    EXPECT_NEAR(v.value(0, 0, 0), std::sqrt(3.f) * 16.f, 1e-4);
}

TEST(SheppLogan, DensitiesOfKnownRegions) {
    // Outside the skull: nothing. Inside the brain, away from the small features: 2 -
    // 0.98.
    EXPECT_FLOAT_EQ(shepp_logan({0.95f, 0.95f, 0.95f}), 0.f);
    EXPECT_NEAR(shepp_logan({0.f, -0.3f, 0.3f}), 1.02f, 1e-5);
    // The skull shell: only the outer ellipsoid.
    EXPECT_NEAR(shepp_logan({0.f, 0.9f, 0.f}), 2.f, 1e-5);
    // Inside ellipsoid 6 (centre (0, 0.1, -0.25), radius 0.046), which lies in
    // ellipsoid 5.
    EXPECT_NEAR(shepp_logan({0.f, 0.1f, -0.25f}), 1.02f + 0.02f + 0.02f, 1e-5);
    Volume v = make_shepp_logan(32);
    EXPECT_EQ(v.dims(), Vec3i(32, 32, 32));
    EXPECT_NEAR(v.range().max, 2.f, 1e-5);
}

TEST(Builtin, ParsesNameAndSize) {
    EXPECT_FALSE(make_builtin("head.fld").has_value());
    EXPECT_EQ(make_builtin("builtin:sphere:20")->dims(), Vec3i(20, 20, 20));
    EXPECT_EQ(make_builtin("builtin:marschner-lobb")->dims(), Vec3i(41, 41, 41));
    EXPECT_THROW(make_builtin("builtin:teapot"), Error);
    EXPECT_THROW(make_builtin("builtin:sphere:0"), Error);
    EXPECT_THROW(make_builtin("builtin:sphere:12x"), Error);
    EXPECT_THROW(make_builtin("builtin:sphere:99999"), Error);
}

// Each voxel is the field at its grid point in full-scale units plus up to 2% noise,
// rounded: 255 for uint8, 4095 (12 bits) for uint16, whichever the size asks for.
TEST(CtLike, VoxelsAreTheFieldInTheRequestedType) {
    constexpr int n = 9;
    for (bool wide : {false, true}) {
        const Volume volume = make_ct_like(n, wide);
        EXPECT_EQ(volume.type(), wide ? VoxelType::UInt16 : VoxelType::UInt8);
        const float full_scale = wide ? 4095.f : 255.f;
        for (Vec3i v : {Vec3i(0, 0, 0), Vec3i(4, 4, 4), Vec3i(4, 2, 6), Vec3i(8, 5, 1)}) {
            auto coordinate = [](int i) { return -1.f + 2.f * float(i) / float(n - 1); };
            const float field =
                ct_like({coordinate(v.x), coordinate(v.y), coordinate(v.z)}) * full_scale;
            const float value = volume.value(v.x, v.y, v.z);
            EXPECT_GE(value, std::floor(field)) << v.x << " " << v.y << " " << v.z;
            EXPECT_LE(value, std::ceil(field + 0.02f * full_scale))
                << v.x << " " << v.y << " " << v.z;
        }
    }
    // By default uint8 up to 256^3, uint16 above.
    EXPECT_EQ(make_ct_like(8).type(), VoxelType::UInt8);
}

}  // namespace
}  // namespace volvis
