// The directional light on a sphere, whose normals are known at every pixel: Gooch's
// cool and warm tones on the sides away from and towards the light, and Phong's
// highlight where the half-vector between the light and the viewer meets the sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "volvis/render/camera.h"
#include "volvis/render/renderer.h"
#include "volvis/render/shading.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

constexpr float kRadius = 20.f;
constexpr int kSize = 128;

// The isosurface of make_sphere() at kRadius (a sphere about the centre) seen along -y.
Scene sphere_scene(ShadingModel model) {
    Scene scene;
    scene.mode = RenderMode::Isosurface;
    scene.iso.value = kRadius;
    scene.iso.color = {0.5f, 0.5f, 0.5f};
    scene.shading.model = model;
    scene.view.azimuth = 180.f;
    scene.image.width = scene.image.height = kSize;
    return scene;
}

// For each pixel whose ray meets the sphere but within a few pixels of its rim, calls f with the pixel and
// the sphere's normal there, in the view's frame (x right, y up, z towards the viewer).
template <typename F>
void for_each_sphere_pixel(const Scene& scene, const Volume& volume, F&& f) {
    const Camera camera(resolve_scene(scene, volume).view, Vec3f(63.f, 63.f, 63.f), kSize,
                        kSize);
    const Vec3f centre{31.5f, 31.5f, 31.5f};
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const Vec3f o = camera.ray(float(x), float(y)).origin - centre;
            const float sx = dot(o, camera.right()) / kRadius,
                        sy = dot(o, camera.up()) / kRadius;
            if (sx * sx + sy * sy > 0.95f) continue;
            f(x, y, Vec3f{sx, sy, std::sqrt(1.f - sx * sx - sy * sy)});
        }
}

TEST(Lighting, GoochShowsTheCoolToneAwayFromTheDefaultLight) {
    const auto sphere = std::make_shared<const Volume>(make_sphere(64));
    const Scene scene = sphere_scene(ShadingModel::Gooch);
    const Image image = render(sphere, scene);
    const Vec3f light = light_direction(scene.shading.light);
    // With base 0.5 grey, cool (0.1, 0.1, 0.5) and warm (0.7, 0.7, 0.3) blend by t = (1 +
    // n.l) / 2 to blue = red at n.l = 0: beyond a margin either side one tone wins. A
    // headlight never turns a visible surface away (n.l >= 0 everywhere).
    int cool = 0, warm = 0;
    for_each_sphere_pixel(scene, *sphere, [&](int x, int y, Vec3f n) {
        const Rgba& c = image.at(x, y);
        const float n_dot_l = dot(n, light);
        if (n_dot_l < -0.15f) {
            ++cool;
            EXPECT_GT(c.b, c.r) << x << "," << y;
        } else if (n_dot_l > 0.15f) {
            ++warm;
            EXPECT_GT(c.r, c.b) << x << "," << y;
        }
    });
    EXPECT_GT(cool, 50);  // a crescent at the rim, 41 degrees from the light's side
    EXPECT_GT(warm, 500);
}

TEST(Lighting, PhongHighlightLiesOnTheHalfVector) {
    const auto sphere = std::make_shared<const Volume>(make_sphere(64));
    for (LightSettings light : {LightSettings{}, LightSettings{40.f, -20.f}}) {
        SCOPED_TRACE(testing::Message() << light.azimuth << ", " << light.elevation);
        Scene scene = sphere_scene(ShadingModel::Phong);
        scene.shading.light = light;
        // A sharp highlight on a dim diffuse term, nowhere clamped.
        scene.shading.phong = {0.f, 0.3f, 0.6f, 200.f};
        const Image image = render(sphere, scene);
        // Orthographic: the viewer lies along +z of the view's frame everywhere.
        const Vec3f half = normalize(light_direction(light) + Vec3f{0.f, 0.f, 1.f});
        float brightest = -1.f, miss = 0.f;
        for_each_sphere_pixel(scene, *sphere, [&](int x, int y, Vec3f n) {
            if (image.at(x, y).r > brightest)
                brightest = image.at(x, y).r, miss = length(n - half) * kRadius;
        });
        // Within a voxel and a half of the sphere's surface (a pixel is 0.86 voxels).
        EXPECT_LT(miss, 1.5f);
        EXPECT_GT(brightest, 0.6f);
    }
}

}  // namespace
}  // namespace volvis
