// Volumetric shadows against the transmittance of known geometry: a semi-transparent slab
// hovering over an opaque floor, lit from the side and from a point above it. A floor
// point whose path to the light crosses the slab is dimmed by exp(-optical depth of the
// slab along that path); one whose path misses it keeps its colour exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "volvis/render/camera.h"
#include "volvis/render/renderer.h"
#include "volvis/transfer/transfer_function_1d.h"

namespace volvis {
namespace {

constexpr int kSide = 64;
constexpr int kFloorTop = 16;  // the floor fills z <= 16
// The slab fills x in [kSlabX0, kSlabX1], z in [kSlabZ0, kSlabZ1], every y.
constexpr int kSlabZ0 = 36, kSlabZ1 = 40;
constexpr float kSlabOpacity = 0.2f;  // per voxel
constexpr int kImage = 128;

std::shared_ptr<const Volume> slab_over_floor(int slab_x0, int slab_x1) {
    auto volume =
        std::make_shared<Volume>(Vec3i(kSide, kSide, kSide), VoxelType::Float32);
    for (int z = 0; z < kSide; ++z)
        for (int y = 0; y < kSide; ++y)
            for (int x = 0; x < kSide; ++x) {
                const bool slab =
                    x >= slab_x0 && x <= slab_x1 && z >= kSlabZ0 && z <= kSlabZ1;
                volume->data<float>()[volume->index(x, y, z)] = z <= kFloorTop ? 1.f
                                                                : slab         ? 0.5f
                                                                               : 0.f;
            }
    volume->update_range();
    return volume;
}

// Seen from above (orthographic, 2 degrees off -z), unshaded: the floor is white and
// opaque, the slab's voxels have opacity kSlabOpacity, what lies between them is clear.
Scene top_view() {
    Scene scene;
    scene.view.look_at = LookAt{{31.5f, 25.f, 200.f}, {31.5f, 31.5f, 31.5f}, {0, 1, 0}};
    scene.image.width = scene.image.height = kImage;
    scene.shading.model = ShadingModel::None;
    scene.transfer_function = TransferFunction1D({{0.f, {1.f, 1.f, 1.f, 0.f}},
                                                  {0.5f, {1.f, 1.f, 1.f, kSlabOpacity}},
                                                  {1.f, {1.f, 1.f, 1.f, 1.f}}});
    return scene;
}

// The view-frame light settings of the world direction `to_light` for `scene`.
LightSettings light_towards(const Scene& scene, const Volume& volume, Vec3f to_light) {
    const Camera camera(resolve_scene(scene, volume).view, Vec3f(63.f, 63.f, 63.f),
                        kImage, kImage);
    const Vec3f v{dot(to_light, camera.right()), dot(to_light, camera.up()),
                  -dot(to_light, camera.forward())};
    const float degrees = 180.f / std::numbers::pi_v<float>;
    return {std::atan2(v.x, v.z) * degrees, std::asin(v.y) * degrees};
}

// The pixel that shows the floor's surface at (x, 31.5).
Rgba floor_pixel(const Image& image, const Scene& scene, const Volume& volume, float x) {
    const Camera camera(resolve_scene(scene, volume).view, Vec3f(63.f, 63.f, 63.f),
                        kImage, kImage);
    const ImagePoint at = *camera.image_position({x, 31.5f, float(kFloorTop) + 0.5f});
    return image.at(int(at.x), int(at.y));
}

// The optical depth of the slab along a path through it at `cos_theta` to the vertical:
// its five planes of voxels, each a voxel of opacity kSlabOpacity, the ramps of the
// reconstruction at either face adding half a voxel each.
double slab_transmittance(double cos_theta) {
    const double thickness = kSlabZ1 - kSlabZ0 + 1;
    return std::pow(1.0 - kSlabOpacity, thickness / cos_theta);
}

TEST(Shadows, ASlabCastsItsTransmittanceOnTheFloorUnderADirectionalLight) {
    auto volume = slab_over_floor(36, 58);
    Scene off = top_view();
    Scene on = off;
    on.shading.shadows.enabled = true;
    // At 45 degrees from the vertical, towards +x: the floor's points x in [19, 31] see
    // the light through the whole slab, those with x <= 8 past its left face.
    on.shading.light = light_towards(on, *volume, normalize(Vec3f{1.f, 0.f, 1.f}));
    const Image lit = render(volume, off), shadowed = render(volume, on);
    const double expected = slab_transmittance(std::sqrt(0.5));
    for (float x : {21.f, 25.f, 29.f}) {
        const Rgba before = floor_pixel(lit, off, *volume, x),
                   after = floor_pixel(shadowed, on, *volume, x);
        EXPECT_GT(before.r, 0.9f);
        EXPECT_NEAR(after.r / before.r, expected, 0.02) << x;
        EXPECT_EQ(after.a, before.a) << x;  // shadows change colour, not opacity
    }
    for (float x : {2.f, 5.f, 8.f}) {
        const Rgba before = floor_pixel(lit, off, *volume, x),
                   after = floor_pixel(shadowed, on, *volume, x);
        EXPECT_EQ(after, before) << x;
    }
}

TEST(Shadows, APointLightAboveTheSlabCastsAWiderShadow) {
    // The slab spans x in [23, 40] about the volume's centre, 31.5; the light lies above
    // the centre, 0.6 half diagonals (32.7 voxels) up, at z = 64.2.
    auto volume = slab_over_floor(23, 40);
    Scene off = top_view();
    Scene on = off;
    on.shading.shadows.enabled = true;
    on.shading.light = light_towards(on, *volume, {0.f, 0.f, 1.f});
    on.shading.light.distance = 0.6f;
    const float light_z = 31.5f + 0.6f * 0.5f * std::sqrt(3.f) * 63.f;
    const Image lit = render(volume, off), shadowed = render(volume, on);
    // x = 43 lies three voxels beyond the slab's face, and a light straight above would
    // leave it lit; the path to the point crosses the slab's planes at x within [37, 39].
    const Vec3f path{31.5f - 43.f, 0.f, light_z - float(kFloorTop) - 0.5f};
    const double expected = slab_transmittance(path.z / length(path));
    const Rgba before = floor_pixel(lit, off, *volume, 43.f),
               after = floor_pixel(shadowed, on, *volume, 43.f);
    EXPECT_NEAR(after.r / before.r, expected, 0.03);
    Scene directional = on;
    directional.shading.light.distance = 0.f;
    EXPECT_EQ(floor_pixel(render(volume, directional), directional, *volume, 43.f),
              before);
}

TEST(Shadows, StrengthZeroAndOffGiveTheSameImage) {
    auto volume = slab_over_floor(36, 58);
    Scene off = top_view();
    off.shading.model = ShadingModel::Phong;
    Scene zero = off;
    zero.shading.shadows.enabled = true;
    zero.shading.shadows.strength = 0.f;
    const Image a = render(volume, off), b = render(volume, zero);
    for (int y = 0; y < kImage; ++y)
        for (int x = 0; x < kImage; ++x)
            ASSERT_EQ(a.at(x, y), b.at(x, y)) << x << "," << y;
}

}  // namespace
}  // namespace volvis
