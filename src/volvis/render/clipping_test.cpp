// Clipping planes and the crop box against geometry whose answer is known: the disc a
// plane through a sphere's centre exposes, and the voxels a crop box leaves.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>

#include "volvis/render/camera.h"
#include "volvis/render/renderer.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/ct_phantom.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

constexpr float kRadius = 20.f;  // of the opaque ball inside builtin:sphere

// The ball of radius kRadius about the centre of make_sphere() (whose value is the
// distance from it), opaque red inside, clear outside.
Scene opaque_ball(Vec3f eye, Vec3f centre) {
    Scene scene;
    scene.mode = RenderMode::Composite;
    scene.shading.model = ShadingModel::None;
    scene.view.look_at = LookAt{eye, centre, {0, 0, 1}};
    scene.image.width = scene.image.height = 128;
    scene.transfer_function = TransferFunction1D({{0.f, {1, 0, 0, 1}},
                                                  {kRadius - 0.05f, {1, 0, 0, 1}},
                                                  {kRadius + 0.05f, {1, 0, 0, 0}},
                                                  {100.f, {1, 0, 0, 0}}});
    return scene;
}

// Seen from the side a plane through the centre cuts away, along its normal, the ball's
// cut face is a disc of radius kRadius at the plane's depth: the pixels whose first
// visible sample lies within a step of the plane cover pi r^2 in the image's pixel scale
// (within the pixels its rim crosses). Without the cut the ball's front lies nearer.
TEST(Clipping, APlaneThroughTheCentreOfASphereExposesADiscOfItsArea) {
    const auto sphere = std::make_shared<const Volume>(make_sphere(64));
    const Vec3f centre{31.5f, 31.5f, 31.5f};
    for (Vec3f normal : {Vec3f{0.f, -1.f, 0.f}, Vec3f{1.f, 2.f, 2.f} * (1.f / 3.f)})
        for (bool packets : {true, false}) {
            SCOPED_TRACE(testing::Message() << normal.x << "," << normal.y << ","
                                            << normal.z << (packets ? " packets" : ""));
            const Vec3f eye = centre + normal * 100.f;
            Scene scene = opaque_ball(eye, centre);
            RenderOptions options;
            options.depth = true;
            options.packets = packets;
            const Image uncut = render(sphere, scene, options);
            scene.clip.planes = {{normal, dot(normal, centre)}};
            const Image cut = render(sphere, scene, options);

            const Camera camera(resolve_scene(scene, *sphere).view,
                                Vec3f(63.f, 63.f, 63.f), 128, 128);
            const float pixel =
                length(camera.ray(1.f, 0.f).origin - camera.ray(0.f, 0.f).origin);
            auto on_plane = [&](const Image& image) {
                int count = 0;
                for (int y = 0; y < 128; ++y)
                    for (int x = 0; x < 128; ++x) {
                        const Ray r = camera.ray(float(x), float(y));
                        const float plane_depth =
                            dot(centre - r.origin, normal) / dot(r.direction, normal);
                        count += image.at(x, y).a > 0.5f &&
                                 std::abs(image.depth(x, y) - plane_depth) <= 1.f;
                    }
                return count;
            };
            const double disc = std::numbers::pi * kRadius * kRadius / (pixel * pixel);
            const double rim = 2.0 * std::numbers::pi * kRadius / pixel;
            EXPECT_NEAR(on_plane(cut), disc, 0.25 * rim);
            EXPECT_LT(on_plane(uncut), 0.1 * disc);
        }
}

Volume field_volume(Vec3i dims, const std::function<float(int, int, int)>& f) {
    Volume v(dims, VoxelType::Float32);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                v.data<float>()[v.index(x, y, z)] = f(x, y, z);
    v.update_range();
    return v;
}

// MIP along +y of a ramp v = x whose maxima (1000) lie outside the crop box, beyond
// x = 35 and before y = 5: inside the box x in [0, 20], y in [10, 63], z in [0, 40] the
// maximum along a ray at (x, z) is x, and rays outside it meet nothing.
TEST(Clipping, TheCropBoxRemovesTheVoxelsOutsideIt) {
    const Vec3i dims{48, 64, 48};
    const auto volume = std::make_shared<const Volume>(field_volume(
        dims, [](int x, int y, int) { return x >= 35 || y <= 5 ? 1000.f : float(x); }));
    Scene scene;
    scene.mode = RenderMode::Mip;
    const Vec3f centre{23.5f, 31.5f, 23.5f};
    scene.view.look_at = LookAt{{centre.x, -50.f, centre.z}, centre, {0, 0, 1}};
    scene.image.width = scene.image.height = 96;
    scene.clip.crop = CropBox{{0.f, 10.f, 0.f}, {20.f, 63.f, 40.f}};
    const Camera camera(resolve_scene(scene, *volume).view, Vec3f(dims - Vec3i(1, 1, 1)),
                        96, 96);
    for (bool packets : {true, false}) {
        SCOPED_TRACE(packets ? "packets" : "scalar");
        RenderOptions options;
        options.mip_values = true;
        options.packets = packets;
        const Image image = render(volume, scene, options);
        int inside = 0, outside = 0;
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; ++x) {
                const Vec3f o = camera.ray(float(x), float(y)).origin;
                const Rgba& pixel = image.at(x, y);
                if (o.x > 0.01f && o.x < 19.99f && o.z > 0.01f && o.z < 39.99f) {
                    ++inside;
                    ASSERT_NEAR(pixel.r, o.x, 1e-3f) << x << "," << y;
                } else if (o.x > 20.01f || o.x < -0.01f || o.z > 40.01f || o.z < -0.01f) {
                    ++outside;
                    ASSERT_EQ(pixel.a, 0.f) << x << "," << y;
                }
            }
        EXPECT_GT(inside, 700);  // 20 x 40 voxels at 0.9 voxels a pixel
        EXPECT_GT(outside, 1000);
    }
}

// The packets clip their rays as their scalar references do.
TEST(Clipping, PacketsMatchTheScalarReference) {
    const auto ct = std::make_shared<const Volume>(make_ct_like(64));
    for (RenderMode mode :
         {RenderMode::Mip, RenderMode::Composite, RenderMode::Isosurface}) {
        SCOPED_TRACE(to_string(mode));
        Scene scene;
        scene.mode = mode;
        scene.view.azimuth = 30.f, scene.view.elevation = 20.f;
        scene.image.width = scene.image.height = 64;
        scene.sampling.early_termination = 1.f;
        scene.transfer_function = transfer_function_preset("ct-bone", ct->range());
        scene.iso.value = 0.45f * ct->range().max;
        scene.clip.planes = {{{1.f, 1.f, 0.f}, 60.f}, {{0.f, 0.f, -1.f}, -20.f}};
        scene.clip.crop = CropBox{{5.f, 0.f, 0.f}, {60.f, 50.f, 63.f}};
        RenderOptions scalar;
        scalar.packets = false;
        const std::vector<std::uint8_t> a = render(ct, scene).to_rgba8({0, 0, 0, 1}),
                                        b = render(ct, scene, scalar)
                                                .to_rgba8({0, 0, 0, 1});
        std::size_t off = 0;
        for (std::size_t i = 0; i < a.size(); ++i)
            off += std::abs(int(a[i]) - int(b[i])) > 1;
        EXPECT_LE(double(off) / double(a.size()), 0.002);
        // The cuts removed something.
        EXPECT_NE(a, render(ct,
                            [&] {
                                Scene uncut = scene;
                                uncut.clip = {};
                                return uncut;
                            }())
                         .to_rgba8({0, 0, 0, 1}));
    }
}

// Flat cut faces shade the first sample behind the cut with the plane's one normal: the
// disc a plane 10 voxels in front of the ball's centre exposes, opaque from its first
// sample, is one colour; shaded from the gradient of the distance field, which points
// away from the centre and so turns from the viewer towards the disc's rim, it is not.
TEST(Clipping, FlatCutFacesShadeTheDiscInOneColour) {
    const auto sphere = std::make_shared<const Volume>(make_sphere(64));
    const Vec3f centre{31.5f, 31.5f, 31.5f}, normal{0.f, -1.f, 0.f};
    Scene scene = opaque_ball(centre + normal * 100.f, centre);
    scene.shading.model = ShadingModel::Phong;
    scene.clip.planes = {{normal, dot(normal, centre) + 10.f}};
    auto colours_in_disc = [&](bool flat) {
        scene.clip.flat_faces = flat;
        const Image image = render(sphere, scene);
        std::vector<float> reds;
        // Pixels well inside the disc (its radius, 17 voxels, is some 20 pixels).
        for (int y = 54; y < 74; ++y)
            for (int x = 54; x < 74; ++x) reds.push_back(image.at(x, y).r);
        return reds;
    };
    const std::vector<float> flat = colours_in_disc(true),
                             shaded = colours_in_disc(false);
    const auto [flat_lo, flat_hi] = std::minmax_element(flat.begin(), flat.end());
    EXPECT_EQ(*flat_lo, *flat_hi);
    const auto [lo, hi] = std::minmax_element(shaded.begin(), shaded.end());
    EXPECT_GT(*hi - *lo, 0.05f);
}

// An isosurface cut through its inside shows a cap: the ball of radius kRadius where 40
// minus the distance from the centre is above 40 - kRadius, cut through the centre and
// seen along the plane's normal, is a disc of pi r^2 pixels at the plane's depth (within
// the pixels its rim crosses), flat-shaded in one colour. Without caps the rays through
// the disc would show the far side of the ball.
TEST(Clipping, AnIsosurfaceCutThroughItsInsideShowsACap) {
    const Vec3i dims{64, 64, 64};
    const Vec3f centre{31.5f, 31.5f, 31.5f};
    const auto ball =
        std::make_shared<const Volume>(field_volume(dims, [&](int x, int y, int z) {
            return 40.f - length(Vec3f(float(x), float(y), float(z)) - centre);
        }));
    const Vec3f normal = Vec3f{1.f, 2.f, 2.f} * (1.f / 3.f);
    Scene scene;
    scene.mode = RenderMode::Isosurface;
    scene.iso.value = 40.f - kRadius;
    scene.view.look_at = LookAt{centre + normal * 100.f, centre, {0, 0, 1}};
    scene.image.width = scene.image.height = 128;
    scene.clip.planes = {{normal, dot(normal, centre)}};
    const Camera camera(resolve_scene(scene, *ball).view, Vec3f(63.f, 63.f, 63.f), 128,
                        128);
    const float pixel = length(camera.ray(1.f, 0.f).origin - camera.ray(0.f, 0.f).origin);
    const double disc = std::numbers::pi * kRadius * kRadius / (pixel * pixel);
    const double rim = 2.0 * std::numbers::pi * kRadius / pixel;
    for (bool flat : {false, true}) {
        SCOPED_TRACE(flat ? "flat" : "from the gradient");
        scene.clip.flat_faces = flat;
        RenderOptions options;
        options.depth = true;
        const Image image = render(ball, scene, options);
        int on_plane = 0;
        float lo = INFINITY, hi = -INFINITY;
        for (int y = 0; y < 128; ++y)
            for (int x = 0; x < 128; ++x) {
                const Ray r = camera.ray(float(x), float(y));
                const float plane_depth =
                    dot(centre - r.origin, normal) / dot(r.direction, normal);
                if (image.at(x, y).a > 0.5f &&
                    std::abs(image.depth(x, y) - plane_depth) <= 0.01f) {
                    ++on_plane;
                    lo = std::min(lo, image.at(x, y).r),
                    hi = std::max(hi, image.at(x, y).r);
                }
            }
        EXPECT_NEAR(on_plane, disc, 0.25 * rim);
        if (flat) {
            EXPECT_EQ(lo, hi);
        }
    }
}

}  // namespace
}  // namespace volvis
