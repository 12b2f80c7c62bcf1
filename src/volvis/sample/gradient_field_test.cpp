#include "volvis/sample/gradient_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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

// The largest magnitude, found kLanes voxels at a time inside the volume, is that of
// the largest voxel gradient to the last bit: in noise of every voxel type, in rows
// whose length leaves a rest after the vectors, with unequal spacings. The noise keeps
// two voxels off the faces, whose one-sided differences would otherwise be the largest.
TEST(GradientField, LargestMagnitudeIsThatOfTheLargestVoxelGradient) {
    for (VoxelType type :
         {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32})
        for (Vec3i dims : {Vec3i{37, 19, 23}, Vec3i{5, 5, 5}, Vec3i{64, 6, 5}}) {
            Volume volume(dims, type, {0.7f, 1.3f, 2.1f});
            std::uint32_t state = 12345u;
            for (int z = 0; z < dims.z; ++z)
                for (int y = 0; y < dims.y; ++y)
                    for (int x = 0; x < dims.x; ++x) {
                        state = state * 1664525u + 1013904223u;  // a fixed sequence
                        auto inside = [](int c, int n) { return c >= 2 && c < n - 2; };
                        if (!inside(x, dims.x) || !inside(y, dims.y) ||
                            !inside(z, dims.z))
                            continue;
                        const std::uint32_t r = state >> 8;
                        const std::size_t i = volume.index(x, y, z);
                        switch (type) {
                            case VoxelType::UInt8:
                                volume.data<std::uint8_t>()[i] = std::uint8_t(r);
                                break;
                            case VoxelType::UInt16:
                                volume.data<std::uint16_t>()[i] = std::uint16_t(r);
                                break;
                            case VoxelType::Int16:
                                volume.data<std::int16_t>()[i] = std::int16_t(r);
                                break;
                            case VoxelType::Float32:
                                volume.data<float>()[i] = float(r) * 1e-3f - 5e3f;
                                break;
                        }
                    }
            volume.update_range();
            const GradientField field(volume);
            float largest = 0.f;
            for (int z = 0; z < dims.z; ++z)
                for (int y = 0; y < dims.y; ++y)
                    for (int x = 0; x < dims.x; ++x) {
                        const Vec3f g = field.at(x, y, z);
                        largest = std::max(largest, g.x * g.x + g.y * g.y + g.z * g.z);
                    }
            EXPECT_GT(largest, 0.f);
            EXPECT_EQ(field.max_magnitude(), std::sqrt(largest))
                << to_string(type) << " " << dims.x << "x" << dims.y << "x" << dims.z;
        }
}

// A single bright voxel anywhere along a row sets the largest magnitude, wherever it
// falls among the row's vectors (their overlapping last one included) and at the faces.
TEST(GradientField, EveryVoxelOfARowCountsTowardsTheLargestMagnitude) {
    for (int width : {37, 64, 5}) {
        const Vec3i dims{width, 7, 7};
        for (int x = 0; x < width; ++x) {
            Volume volume(dims, VoxelType::UInt8);
            volume.data<std::uint8_t>()[volume.index(x, 3, 3)] = 200;
            volume.update_range();
            // Its neighbours' central differences, 100; where it or its neighbour along
            // x lies at a face, that neighbour's one-sided difference along x, 200.
            const float expected = (x <= 1 || x >= width - 2) ? 200.f : 100.f;
            EXPECT_EQ(GradientField(volume).max_magnitude(), expected)
                << "row of " << width << ", bright voxel at " << x;
        }
    }
}

TEST(GradientField, IsExactForLinearFieldsIncludingTheBorder) {
    Vec3f spacing{0.5f, 1.f, 2.f};
    Volume volume = linear_volume({6, 5, 4}, spacing);
    GradientField field(volume);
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

// v = x^2 y + y z^2 - 3 x z: its central differences vary from voxel to voxel, so the
// interpolation between them is not trivially exact.
Volume curved_volume(Vec3i dims) {
    Volume v(dims, VoxelType::Float32);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                v.data<float>()[v.index(x, y, z)] =
                    float(x * x * y + y * z * z - 3 * x * z);
    v.update_range();
    return v;
}

TEST(GradientField, InterpolatesTriLinearlyBetweenTheVoxelGradients) {
    Volume volume = curved_volume({5, 6, 4});
    GradientField field(volume);
    Vec3f p{1.25f, 3.5f, 2.75f};
    auto lerp = [](Vec3f a, Vec3f b, float t) { return a + (b - a) * t; };
    Vec3f c00 = lerp(field.at(1, 3, 2), field.at(2, 3, 2), 0.25f);
    Vec3f c10 = lerp(field.at(1, 4, 2), field.at(2, 4, 2), 0.25f);
    Vec3f c01 = lerp(field.at(1, 3, 3), field.at(2, 3, 3), 0.25f);
    Vec3f c11 = lerp(field.at(1, 4, 3), field.at(2, 4, 3), 0.25f);
    Vec3f expected = lerp(lerp(c00, c10, 0.5f), lerp(c01, c11, 0.5f), 0.75f);
    Vec3f g = field.interpolate(p);
    EXPECT_NEAR(g.x, expected.x, 1e-4f);
    EXPECT_NEAR(g.y, expected.y, 1e-4f);
    EXPECT_NEAR(g.z, expected.z, 1e-4f);
    // At the last voxel, clamped.
    Vec3f last = field.interpolate({9.f, 9.f, 9.f});
    EXPECT_EQ(last.x, field.at(4, 5, 3).x);
    EXPECT_EQ(last.y, field.at(4, 5, 3).y);
    EXPECT_EQ(last.z, field.at(4, 5, 3).z);
}

// The interpolation computes the corners' gradients as at() does, in the cells whose
// differences are all central and in those at the border: the same differences, scaled
// alike, so the result is the interpolation of at() but for the last bit of its steps
// (the compiler may fuse their multiply-adds differently in each).
TEST(GradientField, InterpolatesTheVoxelGradientsToFloatRounding) {
    const Vec3i dims{7, 6, 5};
    Volume volume(dims, VoxelType::UInt16, {0.7f, 1.3f, 2.9f});
    for (std::size_t i = 0; i < volume.voxel_count(); ++i)
        volume.data<std::uint16_t>()[i] = std::uint16_t(i * 2654435761u >> 18);
    volume.update_range();
    GradientField field(volume);
    auto lerp = [](Vec3f a, Vec3f b, float t) { return a + (b - a) * t; };
    int central = 0, border = 0;
    for (int n = 0; n < 400; ++n) {
        const Vec3f p{0.017f * float(n * 37 % 353), 0.013f * float(n * 11 % 384),
                      0.011f * float(n * 7 % 363)};
        const int x = std::min(int(p.x), dims.x - 2), y = std::min(int(p.y), dims.y - 2),
                  z = std::min(int(p.z), dims.z - 2);
        const float fx = p.x - float(x), fy = p.y - float(y), fz = p.z - float(z);
        auto along_x = [&](int j, int k) {
            return lerp(field.at(x, y + j, z + k), field.at(x + 1, y + j, z + k), fx);
        };
        const Vec3f expected = lerp(lerp(along_x(0, 0), along_x(1, 0), fy),
                                    lerp(along_x(0, 1), along_x(1, 1), fy), fz);
        const Vec3f g = field.interpolate(p);
        const float ulps =
            4.f * std::numeric_limits<float>::epsilon() * field.max_magnitude();
        EXPECT_NEAR(g.x, expected.x, ulps) << p.x << " " << p.y << " " << p.z;
        EXPECT_NEAR(g.y, expected.y, ulps) << p.x << " " << p.y << " " << p.z;
        EXPECT_NEAR(g.z, expected.z, ulps) << p.x << " " << p.y << " " << p.z;
        const bool inside = x >= 1 && x + 2 < dims.x && y >= 1 && y + 2 < dims.y &&
                            z >= 1 && z + 2 < dims.z;
        (inside ? central : border) += 1;
    }
    EXPECT_GT(central, 20);
    EXPECT_GT(border, 20);
}

// Where the voxels are equal the gradient is exactly 0, in the packets' central cells
// as elsewhere, at float positions of every fraction: differences are subtracted before
// they are weighted, so no rounding residue is left for shading to take for a normal.
TEST(GradientField, IsExactlyZeroOnAPlateau) {
    const Vec3i dims{12, 11, 10};
    Volume volume(dims, VoxelType::Float32, {1.f, 0.5f, 3.f});
    for (std::size_t i = 0; i < volume.voxel_count(); ++i)
        volume.data<float>()[i] = 200.3f;
    volume.update_range();
    GradientField field(volume);
    EXPECT_EQ(field.max_magnitude(), 0.f);
    for (int packet = 0; packet < 64; ++packet) {
        simd::Float x, y, z;
        for (int i = 0; i < simd::kLanes; ++i) {
            const int n = packet * simd::kLanes + i;
            x[i] = 0.0137f * float(n * 13 % 800);
            y[i] = 0.0111f * float(n * 7 % 900);
            z[i] = 0.0093f * float(n * 3 % 960);
        }
        const simd::Vec3 g =
            field.interpolate(volume.data<float>(), x, y, z, simd::splat(-1));
        for (int i = 0; i < simd::kLanes; ++i) {
            EXPECT_EQ(g.x[i], 0.f);
            EXPECT_EQ(g.y[i], 0.f);
            EXPECT_EQ(g.z[i], 0.f);
            const Vec3f one = field.interpolate(Vec3f{x[i], y[i], z[i]});
            EXPECT_EQ(one.x, 0.f);
            EXPECT_EQ(one.y, 0.f);
            EXPECT_EQ(one.z, 0.f);
        }
    }
}

// Gradients computed from the voxels are the field's, for every voxel type, on
// anisotropic voxels, in central cells and in cells at the border (read from the field).
template <typename T>
class VoxelGradients : public ::testing::Test {};
using VoxelTypes = ::testing::Types<std::uint8_t, std::uint16_t, std::int16_t, float>;
TYPED_TEST_SUITE(VoxelGradients, VoxelTypes);

TYPED_TEST(VoxelGradients, AreTheFieldsInterpolatedGradients) {
    using T = TypeParam;
    const Vec3i dims{9, 7, 6};
    Volume volume(dims, VoxelTypeOf<T>::value, {1.f, 0.5f, 2.f});
    // A curved field with differences of every size, within each type's range.
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                volume.data<T>()[volume.index(x, y, z)] =
                    T((x * 37 + y * y * 11 + z * x * 5 + (x ^ y ^ z) * 13) % 251);
    volume.update_range();
    GradientField field(volume);
    int central = 0;
    for (int packet = 0; packet < 512 / simd::kLanes; ++packet) {
        simd::Float x, y, z;
        simd::Mask active;
        for (int i = 0; i < simd::kLanes; ++i) {
            int n = packet * simd::kLanes + i;
            x[i] = -0.3f + 0.071f * float(n % 131);
            y[i] = 6.4f - 0.053f * float(n * 7 % 127);
            z[i] = 0.047f * float(n * 3 % 113);
            active[i] = n % 5 == 4 ? 0 : -1;
            central += active[i] && x[i] >= 1.f && x[i] < 6.f && y[i] >= 1.f &&
                       y[i] < 4.f && z[i] >= 1.f && z[i] < 3.f;
        }
        simd::Vec3 g = field.interpolate(volume.data<T>(), x, y, z, active);
        for (int i = 0; i < simd::kLanes; ++i) {
            Vec3f expected = active[i] ? field.interpolate(Vec3f{x[i], y[i], z[i]})
                                       : Vec3f{0.f, 0.f, 0.f};
            // To the rounding of a different order of the same sums.
            const float tolerance = 1e-4f * (1.f + length(expected));
            EXPECT_NEAR(g.x[i], expected.x, tolerance) << "lane " << i;
            EXPECT_NEAR(g.y[i], expected.y, tolerance) << "lane " << i;
            EXPECT_NEAR(g.z[i], expected.z, tolerance) << "lane " << i;
        }
    }
    EXPECT_GT(central, 20);  // the voxels' own path was taken
}

}  // namespace
}  // namespace volvis
