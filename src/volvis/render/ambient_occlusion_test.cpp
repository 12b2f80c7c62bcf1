// Ambient occlusion against counted neighbourhoods: nothing in empty surroundings or in
// front of a flat wall, the share of the cube beyond half filled inside a cavity, and
// more the deeper a hole is drilled; and the lit images it gives: no speckle on a
// plateau, the same whatever the thread count.
#include "volvis/render/ambient_occlusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "volvis/render/renderer.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

constexpr int kNodes = 32;
const float kOpaque = -std::log(kOpaqueTransmittance);

// Optical depths on kNodes^3 nodes a voxel apart: `solid` ones opaque, the others clear.
template <typename Solid>
NodeGrid depths_of(Solid&& solid) {
    NodeGrid depths({kNodes, kNodes, kNodes}, 1);
    for (int k = 0; k < kNodes; ++k)
        for (int j = 0; j < kNodes; ++j)
            for (int i = 0; i < kNodes; ++i)
                depths.at(i, j, k) = solid(i, j, k) ? kOpaque : 0.f;
    return depths;
}

TEST(AmbientOcclusion, EmptySurroundingsAndAFlatWallOccludeNothing) {
    const NodeGrid empty =
        ambient_occlusion(depths_of([](int, int, int) { return false; }), 4.f);
    for (float v : empty.values) ASSERT_EQ(v, 0.f);
    // A wall filling x < 16: the first clear node in front of it sees 4 of the 9 planes
    // of its cube filled, under half.
    const NodeGrid wall =
        ambient_occlusion(depths_of([](int i, int, int) { return i < 16; }), 4.f);
    for (int i = 16; i < kNodes; ++i) EXPECT_EQ(wall.at(i, 16, 16), 0.f) << i;
    // Inside the wall, the share of the cube beyond half that is filled: 2 (5/9) - 1 one
    // node in.
    EXPECT_NEAR(wall.at(15, 16, 16), 2.f * 5.f / 9.f - 1.f, 1e-3f);
}

TEST(AmbientOcclusion, ACavityIsOccludedByTheShareOfItsCubeThatIsFilled) {
    // A solid block with a clear cube of 3^3 nodes about (16, 16, 16): its centre's cube
    // of 9^3 nodes holds 729 - 27 filled.
    const NodeGrid cavity = ambient_occlusion(
        depths_of([](int i, int j, int k) {
            return std::abs(i - 16) > 1 || std::abs(j - 16) > 1 || std::abs(k - 16) > 1;
        }),
        4.f);
    EXPECT_NEAR(cavity.at(16, 16, 16), 2.f * 702.f / 729.f - 1.f, 1e-3f);
}

TEST(AmbientOcclusion, GrowsAlongAHoleDrilledIntoAWall) {
    // A wall filling x < 24, a hole of 3 x 3 nodes drilled into it along x about
    // (., 16, 16) down to x = 4.
    const NodeGrid hole = ambient_occlusion(
        depths_of([](int i, int j, int k) {
            const bool drilled = i >= 4 && std::abs(j - 16) <= 1 && std::abs(k - 16) <= 1;
            return i < 24 && !drilled;
        }),
        4.f);
    EXPECT_EQ(hole.at(24, 16, 16), 0.f);  // in front of the wall
    float previous = 0.f;
    for (int i = 23; i >= 8; --i) {
        EXPECT_GE(hole.at(i, 16, 16), previous) << i;
        previous = hole.at(i, 16, 16);
    }
    // Deep in the hole every plane of the cube is the wall's: 81 - 9 nodes of 81 filled.
    EXPECT_NEAR(hole.at(12, 16, 16), 2.f * 72.f / 81.f - 1.f, 1e-3f);
}

// A plateau (the plateau shading test's block of 200 in zeros, seen along x through its
// middle): every ray crosses the same constant values, and shadows and occlusion that
// vary with position vary smoothly, with no speckle from pixel to pixel.
TEST(VolumeLighting, APlateauGetsNoSpeckle) {
    auto volume = std::make_shared<Volume>(Vec3i(64, 64, 96), VoxelType::UInt8);
    for (int z = 0; z < 96; ++z)
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x)
                volume->data<std::uint8_t>()[volume->index(x, y, z)] =
                    z >= 16 && z < 80 ? 200 : 0;
    volume->update_range();
    Scene scene;
    scene.view.look_at = LookAt{{-5.f, 31.5f, 47.5f}, {31.5f, 31.5f, 47.5f}, {0, 0, 1}};
    scene.image.width = scene.image.height = 96;
    scene.transfer_function = TransferFunction1D(
        {{0.f, {0.8f, 0.6f, 0.4f, 0.f}}, {255.f, {0.8f, 0.6f, 0.4f, 0.1f}}});
    scene.shading.shadows.enabled = true;
    scene.shading.ambient_occlusion.strength = 1.f;
    const Image image = render(volume, scene);
    // The pixels through the block's middle (1.35 voxels a pixel): z within 11 voxels of
    // its centre, y within 22 of the volume's.
    float largest_step = 0.f;
    for (int y = 40; y < 56; ++y)
        for (int x = 32; x < 64; ++x) {
            largest_step =
                std::max(largest_step, std::abs(image.at(x + 1, y).r - image.at(x, y).r));
            largest_step =
                std::max(largest_step, std::abs(image.at(x, y + 1).r - image.at(x, y).r));
        }
    EXPECT_LT(largest_step, 0.01f);
    EXPECT_GT(image.at(48, 48).r, 0.f);
}

TEST(VolumeLighting, TheSameWhateverTheThreadsAndPackets) {
    auto volume = std::make_shared<const Volume>(make_shepp_logan(64));
    for (RenderMode mode : {RenderMode::Composite, RenderMode::Isosurface}) {
        Scene scene;
        scene.mode = mode;
        scene.view.azimuth = 30.f, scene.view.elevation = 20.f;
        scene.image.width = scene.image.height = 96;
        scene.shading.shadows.enabled = true;
        scene.shading.ambient_occlusion.strength = 0.7f;
        RenderOptions one, four, rays;
        one.threads = 1, four.threads = 4, rays.packets = false;
        const Image a = render(volume, scene, one), b = render(volume, scene, four),
                    c = render(volume, scene, rays);
        float largest = 0.f;
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; ++x) {
                ASSERT_EQ(a.at(x, y), b.at(x, y)) << x << "," << y;
                largest = std::max(largest, std::abs(a.at(x, y).r - c.at(x, y).r));
            }
        EXPECT_LT(largest, 1e-3f);
    }
}

}  // namespace
}  // namespace volvis
