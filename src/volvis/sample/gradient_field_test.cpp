#include "volvis/sample/gradient_field.h"

#include <gtest/gtest.h>

namespace volvis {
namespace {

Volume linear_volume(Vec3i dims, Vec3f spacing) {
    // v = 2 X + 3 Y - Z in world coordinates (X = x * spacing.x, ...).
    Volume v(dims, VoxelType::Float32, spacing);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                v.data<float>()[v.index(x, y, z)] =
                    2.f * x * spacing.x + 3.f * y * spacing.y - z * spacing.z;
    v.update_range();
    return v;
}

TEST(GradientField, IsExactForLinearFieldsIncludingTheBorder) {
    Vec3f spacing{0.5f, 1.f, 2.f};
    GradientField field(linear_volume({6, 5, 4}, spacing));
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 6; ++x) {
                Vec3f g = field.at(x, y, z);
                EXPECT_NEAR(g.x, 2.f, 1e-5f);
                EXPECT_NEAR(g.y, 3.f, 1e-5f);
                EXPECT_NEAR(g.z, -1.f, 1e-5f);
            }
    Vec3f g = field.interpolate({2.3f, 0.7f, 2.9f});
    EXPECT_NEAR(g.x, 2.f, 1e-5f);
    EXPECT_NEAR(g.y, 3.f, 1e-5f);
    EXPECT_NEAR(g.z, -1.f, 1e-5f);
    EXPECT_NEAR(field.max_magnitude(), std::sqrt(14.f), 1e-5f);
}

TEST(GradientField, CentralDifferencesInsideOneSidedAtTheBorder) {
    // v = x^2 along x: central difference at x is ((x+1)^2 - (x-1)^2) / 2 = 2x exactly,
    // the one-sided one at x = 0 is 1 and at x = 4 is 16 - 9 = 7.
    Volume v({5, 1, 1}, VoxelType::UInt8);
    for (int x = 0; x < 5; ++x) v.data<std::uint8_t>()[x] = std::uint8_t(x * x);
    GradientField field(v);
    EXPECT_FLOAT_EQ(field.at(0, 0, 0).x, 1.f);
    EXPECT_FLOAT_EQ(field.at(2, 0, 0).x, 4.f);
    EXPECT_FLOAT_EQ(field.at(3, 0, 0).x, 6.f);
    EXPECT_FLOAT_EQ(field.at(4, 0, 0).x, 7.f);
    EXPECT_FLOAT_EQ(field.at(2, 0, 0).y, 0.f);  // a single voxel along y: no derivative
    EXPECT_FLOAT_EQ(field.interpolate({2.5f, 0.f, 0.f}).x, 5.f);
}

}  // namespace
}  // namespace volvis
