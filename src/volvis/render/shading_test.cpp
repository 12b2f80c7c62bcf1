#include "volvis/render/shading.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volvis {
namespace {

void expect_rgb(Rgb a, Rgb b, float eps = 1e-5f) {
    EXPECT_NEAR(a.r, b.r, eps);
    EXPECT_NEAR(a.g, b.g, eps);
    EXPECT_NEAR(a.b, b.b, eps);
}

// The viewer, and in the tests of a headlight the light too, along +z.
const Vec3f kToEye{0, 0, 1};
// The volume's largest gradient magnitude, which the gradients below are significant
// against.
constexpr float kMaxGradient = 4.f;

TEST(Light, DirectionInTheViewsFrame) {
    auto expect_vec = [](Vec3f a, Vec3f b) {
        EXPECT_NEAR(a.x, b.x, 1e-6f);
        EXPECT_NEAR(a.y, b.y, 1e-6f);
        EXPECT_NEAR(a.z, b.z, 1e-6f);
    };
    expect_vec(light_direction({0.f, 0.f}), {0, 0, 1});   // a headlight
    expect_vec(light_direction({90.f, 0.f}), {1, 0, 0});  // to the right
    expect_vec(light_direction({0.f, 90.f}), {0, 1, 0});  // above
    expect_vec(light_direction({-30.f, 30.f}),
               {-0.25f * std::sqrt(3.f), 0.5f, 0.75f});  // the default key light
}

TEST(Phong, FacingALightSixtyDegreesOffTheViewer) {
    ShadingSettings s;
    s.phong.shininess = 2.f;
    // n = l: n.l = 1, n.v = l.v = 0.5, so R.v = 2 * 0.5 - 0.5 and the highlight is
    // 0.2 * 0.5^2.
    const Vec3f light{std::sqrt(3.f) / 2.f, 0.f, 0.5f};
    const float c = 0.5f * 0.8f + 0.05f;
    expect_rgb(shade(s, {0.5f, 0.5f, 0.5f}, light * 2.f, kMaxGradient, kToEye, light),
               {c, c, c});
}

TEST(Phong, ALightBehindTheSurfaceLeavesTheAmbientTerm) {
    ShadingSettings s;
    expect_rgb(shade(s, {0.5f, 1.f, 0.f}, {0, 0, 1}, kMaxGradient, kToEye, {0, 0, -1}),
               {0.05f, 0.1f, 0.f});
}

TEST(Gooch, TurnedAwayFromTheLightIsAllCool) {
    ShadingSettings s;
    s.model = ShadingModel::Gooch;
    // n.l = -1: (0, 0, b) + alpha c.
    expect_rgb(shade(s, {0.5f, 0.5f, 0.5f}, {0, 0, 2}, kMaxGradient, kToEye, {0, 0, -1}),
               {0.1f, 0.1f, 0.5f});
}

TEST(Phong, FacingTheHeadlight) {
    ShadingSettings s;  // ka 0.1, kd 0.7, ks 0.2, shininess 100
    // n.l = 1: 0.1 c + 0.7 c + 0.2 (R.V = 1).
    expect_rgb(shade(s, {0.5f, 0.25f, 1.f}, {0, 0, 3}, kMaxGradient, kToEye, kToEye),
               {0.5f * 0.8f + 0.2f, 0.25f * 0.8f + 0.2f, 1.f});  // blue clamps at 1
}

TEST(Phong, AtSixtyDegreesAndTwoSided) {
    ShadingSettings s;
    s.phong.shininess = 2.f;
    // n.l = 0.5, R.V = 2 (0.5)^2 - 1 < 0: no highlight. The normal points away from the
    // viewer: two-sided shading flips it.
    Vec3f g{std::sqrt(3.f) / 2.f, 0.f, -0.5f};
    expect_rgb(shade(s, {1.f, 0.5f, 0.f}, g * 4.f, kMaxGradient, kToEye, kToEye),
               {0.1f + 0.35f, 0.5f * 0.45f, 0.f});
    // n.l = cos 30 degrees: R.V = 2 * 0.75 - 1 = 0.5, highlight 0.2 * 0.5^2 = 0.05.
    Vec3f g30{0.5f, 0.f, std::sqrt(3.f) / 2.f};
    float diffuse = 0.1f + 0.7f * std::sqrt(3.f) / 2.f;
    expect_rgb(shade(s, {0.5f, 0.5f, 0.5f}, g30, kMaxGradient, kToEye, kToEye),
               {0.5f * diffuse + 0.05f, 0.5f * diffuse + 0.05f, 0.5f * diffuse + 0.05f});
}

TEST(Shading, NoneAndZeroGradientLeaveTheColour) {
    ShadingSettings s;
    expect_rgb(shade(s, {0.3f, 0.6f, 0.9f}, {0, 0, 0}, kMaxGradient, kToEye, kToEye),
               {0.3f, 0.6f, 0.9f});
    s.model = ShadingModel::None;
    expect_rgb(shade(s, {0.3f, 0.6f, 0.9f}, {1, 0, 0}, kMaxGradient, kToEye, kToEye),
               {0.3f, 0.6f, 0.9f});
}

TEST(Shading, InsignificantGradientsLeaveTheColour) {
    const Rgb c{0.5f, 0.25f, 1.f}, lit{0.5f * 0.8f + 0.2f, 0.25f * 0.8f + 0.2f, 1.f};
    const float largest = 200.f, below = 0.9f * kSignificantGradient * largest,
                above = 1.1f * kSignificantGradient * largest;
    for (ShadingModel model : {ShadingModel::Phong, ShadingModel::Gooch}) {
        ShadingSettings s;
        s.model = model;
        expect_rgb(shade(s, c, {0, 0, below}, largest, kToEye, kToEye), c);
        expect_rgb(shade(s, c, {0, below, 0}, largest, kToEye, kToEye), c);
        const Rgb shaded = shade(s, c, {0, 0, above}, largest, kToEye, kToEye);
        if (model == ShadingModel::Phong) expect_rgb(shaded, lit);
        EXPECT_GT(std::abs(shaded.r - c.r) + std::abs(shaded.g - c.g), 0.1f);
        // Lanes alternate between below and above the threshold.
        simd::Vec3 colors{simd::splat(c.r), simd::splat(c.g), simd::splat(c.b)};
        simd::Vec3 gradients{simd::splat(0.f), simd::splat(0.f), simd::splat(0.f)};
        for (int i = 0; i < simd::kLanes; ++i) gradients.z[i] = i % 2 ? above : below;
        shade(s, colors, gradients, largest,
              {simd::splat(0.f), simd::splat(0.f), simd::splat(1.f)}, kToEye);
        for (int i = 0; i < simd::kLanes; ++i)
            expect_rgb({colors.x[i], colors.y[i], colors.z[i]}, i % 2 ? shaded : c);
    }
}

TEST(Gooch, BlendsCoolToWarm) {
    ShadingSettings s;
    s.model = ShadingModel::Gooch;  // b 0.4, y 0.4, alpha 0.2, beta 0.6
    Rgb c{0.5f, 0.5f, 0.5f};
    // Facing the light: all warm, (y, y, 0) + beta c.
    expect_rgb(shade(s, c, {0, 0, 1}, kMaxGradient, kToEye, kToEye),
               {0.4f + 0.3f, 0.4f + 0.3f, 0.3f});
    // Edge-on: half warm, half cool; cool = (0, 0, b) + alpha c = (0.1, 0.1, 0.5).
    expect_rgb(shade(s, c, {1, 0, 0}, kMaxGradient, kToEye, kToEye),
               {0.5f * 0.7f + 0.5f * 0.1f, 0.5f * 0.7f + 0.5f * 0.1f,
                0.5f * 0.3f + 0.5f * 0.5f});
}

TEST(Enhancement, BoundaryScalesWithNormalisedGradient) {
    ShadingSettings s;
    EXPECT_FLOAT_EQ(enhancement_factor(s, {1, 0, 0}, 2.f, kToEye), 1.f);  // none enabled
    s.boundary = {true, 0.2f, 0.8f, 2.f};
    // |g| / max = 0.5: 0.2 + 0.8 * 0.25.
    EXPECT_FLOAT_EQ(enhancement_factor(s, {0, 3, 4}, 10.f, kToEye), 0.4f);
    EXPECT_FLOAT_EQ(enhancement_factor(s, {0, 0, 0}, 10.f, kToEye), 0.2f);
}

TEST(Enhancement, SilhouetteGrowsTowardsEdgeOnSurfaces) {
    ShadingSettings s;
    s.silhouette = {true, 0.1f, 2.f, 1.f};
    EXPECT_FLOAT_EQ(enhancement_factor(s, {0, 0, 5}, 5.f, kToEye), 0.1f);  // facing
    EXPECT_FLOAT_EQ(enhancement_factor(s, {5, 0, 0}, 5.f, kToEye), 2.1f);  // edge-on
    EXPECT_NEAR(enhancement_factor(s, {3, 0, 4}, 5.f, kToEye), 0.1f + 2.f * 0.2f, 1e-6f);
    s.boundary = {true, 0.f, 1.f, 1.f};
    // Both multiply: boundary 3/6 times silhouette 0.5.
    EXPECT_NEAR(enhancement_factor(s, {3, 0, 0}, 6.f, kToEye), 0.5f * 2.1f, 1e-6f);
}

}  // namespace
}  // namespace volvis
