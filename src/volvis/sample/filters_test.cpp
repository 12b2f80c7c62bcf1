#include "volvis/sample/filters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <type_traits>

namespace volvis {
namespace {

using Field = std::function<float(Vec3f)>;

Volume sample_grid(Vec3i dims, const Field& f) {
    Volume v(dims, VoxelType::Float32);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                v.data<float>()[v.index(x, y, z)] =
                    f(Vec3f(float(x), float(y), float(z)));
    v.update_range();
    return v;
}

// Random positions within [lo, hi] on every axis.
std::vector<Vec3f> random_points(Vec3f lo, Vec3f hi, int n) {
    std::mt19937 rng(1234);
    std::vector<Vec3f> points;
    for (int i = 0; i < n; ++i) {
        Vec3f p;
        for (int a = 0; a < 3; ++a)
            p[a] = std::uniform_real_distribution<float>(lo[a], hi[a])(rng);
        points.push_back(p);
    }
    return points;
}

// A tri-linear field: every product of at most one power of each coordinate.
float trilinear_field(Vec3f p) {
    return 3.f + 0.5f * p.x - 0.25f * p.y + 0.75f * p.z + 0.1f * p.x * p.y -
           0.05f * p.y * p.z + 0.02f * p.x * p.z + 0.01f * p.x * p.y * p.z;
}

float quadratic_field(Vec3f p) {
    return 1.f + 0.3f * p.x - 0.2f * p.y + 0.1f * p.z + 0.05f * p.x * p.x -
           0.04f * p.y * p.y + 0.03f * p.z * p.z + 0.02f * p.x * p.y - 0.01f * p.y * p.z +
           0.015f * p.x * p.z;
}

float linear_field(Vec3f p) { return 2.f + 0.5f * p.x - 1.5f * p.y + 0.25f * p.z; }

TEST(LinearFilter, ReproducesTrilinearFieldsExactly) {
    Vec3i dims{9, 7, 6};
    Volume v = sample_grid(dims, trilinear_field);
    LinearFilter<float> filter(v.data<float>(), dims);
    // The whole box, borders included.
    for (Vec3f p : random_points({0, 0, 0}, {8, 6, 5}, 500))
        EXPECT_NEAR(filter(p), trilinear_field(p), 1e-4f)
            << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(filter({8, 6, 5}), trilinear_field({8, 6, 5}), 1e-5f);
    EXPECT_NEAR(filter({0, 0, 0}), trilinear_field({0, 0, 0}), 1e-5f);
}

TEST(LinearFilter, ClampsOutsideTheVolumeAndHandlesFlatAxes) {
    Vec3i dims{4, 4, 1};
    Volume v = sample_grid(dims, linear_field);
    LinearFilter<float> filter(v.data<float>(), dims);
    EXPECT_NEAR(filter({-3.f, 1.f, 0.f}), linear_field({0.f, 1.f, 0.f}), 1e-5f);
    EXPECT_NEAR(filter({1.5f, 9.f, 0.f}), linear_field({1.5f, 3.f, 0.f}), 1e-5f);
    EXPECT_NEAR(filter({1.5f, 2.5f, 0.4f}), linear_field({1.5f, 2.5f, 0.f}), 1e-5f);
}

TEST(NearestFilter, PicksTheNearestVoxel) {
    Vec3i dims{5, 5, 5};
    Volume v = sample_grid(dims, [](Vec3f p) { return p.x + 10.f * p.y + 100.f * p.z; });
    NearestFilter<float> filter(v.data<float>(), dims);
    EXPECT_EQ(filter({1.4f, 2.6f, 3.2f}), 1.f + 30.f + 300.f);
    EXPECT_EQ(filter({0.6f, 0.4f, 3.9f}), 1.f + 0.f + 400.f);
    EXPECT_EQ(filter({-2.f, 7.f, 4.4f}), 0.f + 40.f + 400.f);
}

TEST(CubicFilter, InterpolatesVoxelValuesEverywhere) {
    Vec3i dims{6, 6, 6};
    Volume v = sample_grid(dims, quadratic_field);
    CubicFilter<float> filter(v.data<float>(), dims);
    for (int z = 0; z < 6; ++z)
        for (int x = 0; x < 6; ++x)
            EXPECT_NEAR(filter(Vec3f(float(x), 3.f, float(z))), v.value(x, 3, z), 1e-5f);
}

TEST(CubicFilter, KeysKernelWithHalfReproducesQuadraticsInside) {
    // Keys (1981): the kernel reproduces quadratic polynomials only for a = -1/2.
    Vec3i dims{10, 9, 8};
    Volume v = sample_grid(dims, quadratic_field);
    CubicFilter<float> filter(v.data<float>(), dims, -0.5f);
    // Inside, where all 4x4x4 taps exist without clamping.
    for (Vec3f p : random_points({1, 1, 1}, {7.99f, 6.99f, 5.99f}, 500))
        EXPECT_NEAR(filter(p), quadratic_field(p), 2e-4f);
}

TEST(CubicFilter, KeysKernelWithHalfGivesExactGradientsOfQuadratics) {
    Vec3i dims{10, 9, 8};
    Volume v = sample_grid(dims, quadratic_field);
    CubicFilter<float> filter(v.data<float>(), dims, -0.5f);
    for (Vec3f p : random_points({1, 1, 1}, {7.99f, 6.99f, 5.99f}, 300)) {
        Vec3f g = filter.gradient(p);
        EXPECT_NEAR(g.x, 0.3f + 0.1f * p.x + 0.02f * p.y + 0.015f * p.z, 2e-4f);
        EXPECT_NEAR(g.y, -0.2f - 0.08f * p.y + 0.02f * p.x - 0.01f * p.z, 2e-4f);
        EXPECT_NEAR(g.z, 0.1f + 0.06f * p.z - 0.01f * p.y + 0.015f * p.x, 2e-4f);
    }
}

TEST(CubicFilter, DefaultKeysKernelReproducesConstantsButNotLinearFields) {
    // For a != -1/2 the Keys kernel is only first-order accurate (Keys 1981): constants
    // are exact, linear fields are not, which is why the exactness tests above use a =
    // -1/2.
    Vec3i dims{10, 10, 10};
    Volume constant = sample_grid(dims, [](Vec3f) { return 7.f; });
    CubicFilter<float> flat(constant.data<float>(), dims);  // a = -0.75
    // To the rounding of 64 weighted taps: up to 1.1e-5 without fused multiply-adds
    // (a build without -march=native), 1e-5 or less with them.
    for (Vec3f p : random_points({0, 0, 0}, {9, 9, 9}, 200)) {
        EXPECT_NEAR(flat(p), 7.f, 2e-5f);
        EXPECT_NEAR(length(flat.gradient(p)), 0.f, 2e-5f);
    }
    Volume ramp = sample_grid(dims, [](Vec3f p) { return p.x; });
    CubicFilter<float> filter(ramp.data<float>(), dims);
    EXPECT_GT(std::abs(filter({4.25f, 4.f, 4.f}) - 4.25f), 0.01f);
    EXPECT_NEAR(filter({4.5f, 4.f, 4.f}), 4.5f,
                1e-5f);  // exact at the symmetric midpoint
}

TEST(KeysKernel, HasTheKnownShape) {
    KeysKernel k{-0.75f};
    EXPECT_FLOAT_EQ(k(0.f), 1.f);
    EXPECT_FLOAT_EQ(k(1.f), 0.f);
    EXPECT_FLOAT_EQ(k(2.f), 0.f);
    EXPECT_FLOAT_EQ(k(0.5f), (1.25f * 0.125f) - (2.25f * 0.25f) + 1.f);
    EXPECT_FLOAT_EQ(k(-1.5f), -0.75f * 3.375f + 3.75f * 2.25f - 6.f * 1.5f + 3.f);
    // Weights sum to one (partition of unity) at any fraction.
    for (float f : {0.f, 0.1f, 0.5f, 0.77f}) {
        float w[4];
        k.weights(f, w);
        EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.f, 1e-6f);
        k.derivative_weights(f, w);
        EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 0.f, 1e-6f);
    }
}

TEST(Filters, WorkOnIntegerVoxelTypes) {
    Volume v({2, 2, 2}, VoxelType::UInt16);
    for (int i = 0; i < 8; ++i) v.data<std::uint16_t>()[i] = std::uint16_t(1000 * i);
    LinearFilter<std::uint16_t> linear(v.data<std::uint16_t>(), v.dims());
    EXPECT_FLOAT_EQ(linear({0.5f, 0.5f, 0.5f}), 3500.f);
    Volume s({3, 1, 1}, VoxelType::Int16);
    s.data<std::int16_t>()[0] = -300;
    s.data<std::int16_t>()[1] = 100;
    s.data<std::int16_t>()[2] = 500;
    LinearFilter<std::int16_t> signed_linear(s.data<std::int16_t>(), s.dims());
    EXPECT_FLOAT_EQ(signed_linear({0.25f, 0.f, 0.f}), -200.f);
    CubicFilter<std::int16_t> cubic(s.data<std::int16_t>(), s.dims());
    EXPECT_FLOAT_EQ(cubic({1.f, 0.f, 0.f}), 100.f);
}

// Packets of sixteen positions must give, lane by lane, the value of the scalar call:
// inside, at the border, beyond it, and on voxels, for every voxel type over its whole
// range (signed values, 16-bit values above 32767). Nearest and tri-linear exactly; the
// 64 products of tri-cubic to float rounding, since the compiler may fuse its multiplies
// and adds differently in the two (the scalar result itself changes with inlining).
template <typename T>
class PacketFilters : public testing::Test {};
using VoxelTypes = testing::Types<std::uint8_t, std::uint16_t, std::int16_t, float>;
TYPED_TEST_SUITE(PacketFilters, VoxelTypes);

template <typename Filter>
void expect_packets_match_single_samples(const char* name, const Filter& filter,
                                         Vec3i dims, float tolerance = 0.f) {
    std::vector<Vec3f> points = random_points(
        {-1.5f, -1.5f, -1.5f}, Vec3f(dims) + Vec3f(0.5f, 0.5f, 0.5f), 16 * 40);
    for (int i = 0; i < 16 * 4; ++i)  // on voxels and at the last one
        points[std::size_t(i)] =
            i < 16 * 3 ? Vec3f(float(i % dims.x), float(i % dims.y), float(i % dims.z))
                       : Vec3f(dims - Vec3i(1, 1, 1));
    for (std::size_t first = 0; first < points.size(); first += simd::kLanes) {
        simd::Float x, y, z;
        for (int i = 0; i < simd::kLanes; ++i) {
            const Vec3f& p = points[first + std::size_t(i)];
            x[i] = p.x, y[i] = p.y, z[i] = p.z;
        }
        simd::Float v = filter(x, y, z);
        for (int i = 0; i < simd::kLanes; ++i)
            EXPECT_NEAR(v[i], filter(Vec3f{x[i], y[i], z[i]}), tolerance)
                << name << " at " << x[i] << ", " << y[i] << ", " << z[i];
    }
}

// The largest voxel of random_volume<T>().
template <typename T>
double largest_voxel() {
    return std::is_same_v<T, float> ? 1e4 : double(std::numeric_limits<T>::max());
}

// Random voxels over the whole range of T (within +-largest_voxel() for float).
template <typename T>
Volume random_volume(Vec3i dims, unsigned seed) {
    Volume v(dims, VoxelTypeOf<T>::value);
    std::mt19937 rng(seed);
    const double lo = std::is_same_v<T, float> ? -largest_voxel<T>()
                                               : double(std::numeric_limits<T>::lowest());
    for (std::size_t i = 0; i < v.voxel_count(); ++i)
        v.data<T>()[i] =
            T(std::uniform_real_distribution<double>(lo, largest_voxel<T>())(rng));
    return v;
}

TYPED_TEST(PacketFilters, GiveTheSingleSampleValues) {
    using T = TypeParam;
    const Vec3i dims{9, 8, 7};
    const Volume v = random_volume<T>(dims, 99);
    const float hi = float(largest_voxel<T>());
    const T* data = v.data<T>();
    expect_packets_match_single_samples("nearest", NearestFilter<T>(data, dims), dims);
    expect_packets_match_single_samples("linear", LinearFilter<T>(data, dims), dims);
    if constexpr (kHasVoxelPairs<T>) {
        // Read from the pairs, the packets' cells give the voxels' values to the bit.
        const VoxelPairs pairs(v);
        expect_packets_match_single_samples("linear, voxel pairs",
                                            LinearFilter<T>(data, dims, &pairs), dims);
        expect_packets_match_single_samples(
            "linear, voxel pairs, 64-bit offsets",
            LinearFilter<T, simd::Long>(data, dims, &pairs), dims);
    }
    const float rounding = 1e-5f * hi;
    expect_packets_match_single_samples("cubic", CubicFilter<T>(data, dims), dims,
                                        rounding);
    expect_packets_match_single_samples(
        "cubic, a = -1/2", CubicFilter<T>(data, dims, -0.5f), dims, rounding);
}

// Packets whose lanes lie close together, as a packet's samples at one step do, which
// CubicFilter reads through SharedFootprint where the CPU can: each wanted lane must
// have the scalar call's value, for lanes spread up to the most that SharedFootprint
// takes along each axis and beyond it, near the volume's last voxel (where the block it
// would load reaches beyond it), and with lanes that are not wanted anywhere, even far
// outside the volume.
TYPED_TEST(PacketFilters, GiveTheSingleSampleValuesWhereTheLanesLieClose) {
    using T = TypeParam;
    const Vec3i dims{23, 19, 21};
    const Volume v = random_volume<T>(dims, 7);
    const CubicFilter<T> filter(v.data<T>(), dims);
    std::mt19937 rng(7);
    auto uniform = [&](float a, float b) {
        return std::uniform_real_distribution<float>(a, b)(rng);
    };
    for (float spread : {1.f, 4.9f, 6.f})
        for (float depth : {0.9f, 1.9f, 3.9f, 5.f})
            for (int packet = 0; packet < 60; ++packet) {
                // Every third packet ends at the volume's far corner.
                const bool at_end = packet % 3 == 0;
                Vec3f base;
                for (int a = 0; a < 3; ++a) {
                    const float extent = a == 2 ? depth : spread;
                    base[a] = at_end ? float(dims[a]) - 2.01f - extent
                                     : uniform(1.f, float(dims[a]) - 3.f - extent);
                }
                simd::Float x, y, z;
                simd::Mask wanted;
                for (int i = 0; i < simd::kLanes; ++i) {
                    wanted[i] = i == 0 || uniform(0.f, 1.f) < 0.8f ? -1 : 0;
                    x[i] = base.x + uniform(0.f, spread);
                    y[i] = base.y + uniform(0.f, spread);
                    z[i] = base.z + uniform(0.f, depth);
                    if (!wanted[i]) x[i] += uniform(-30.f, 30.f);
                }
                const simd::Float values = filter(x, y, z, wanted);
                for (int i = 0; i < simd::kLanes; ++i) {
                    ASSERT_TRUE(std::isfinite(values[i])) << "lane " << i;
                    if (!wanted[i]) continue;
                    ASSERT_NEAR(values[i], filter(Vec3f{x[i], y[i], z[i]}),
                                1e-5f * float(largest_voxel<T>()))
                        << "spread " << spread << " depth " << depth << " at " << x[i]
                        << ", " << y[i] << ", " << z[i];
                }
            }
}

}  // namespace
}  // namespace volvis
