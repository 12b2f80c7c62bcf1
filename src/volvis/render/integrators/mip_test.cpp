// MIP against volumes whose maxima are known: a ramp's maximum lies on a face of the
// volume, between the samples on the grid t = k step.
#include <gtest/gtest.h>

#include <memory>

#include "volvis/render/camera.h"
#include "volvis/render/renderer.h"

namespace volvis {
namespace {

constexpr int kRampLength = 64;

// 0 at x = 0 up to 255 at x = kRampLength - 1, the same in every row.
std::shared_ptr<const Volume> ramp_along_x() {
    Volume v({kRampLength, 16, 16}, VoxelType::Float32);
    for (int z = 0; z < 16; ++z)
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < kRampLength; ++x)
                v.data<float>()[v.index(x, y, z)] = 255.f * float(x) / (kRampLength - 1);
    v.update_range();
    return std::make_shared<const Volume>(std::move(v));
}

Scene mip_from(Vec3f eye, Interpolation interpolation) {
    Scene scene;
    scene.mode = RenderMode::Mip;
    scene.sampling.interpolation = interpolation;
    scene.view.look_at = LookAt{eye, {31.5f, 7.5f, 7.5f}, {0, 0, 1}};
    scene.view.zoom = 3.f;  // the 15 x 15 voxel face over some 30 x 30 pixels
    scene.image.width = scene.image.height = 48;
    return scene;
}

// Every pixel whose ray crosses the face x = kRampLength - 1 (found from the camera's
// rays, not the renderer's segments) holds 255 with MIP, in the scalar and the packet
// paths and with every filter: each interpolates the voxels it lies on.
void expect_the_ramp_top_where_rays_cross_its_face(Vec3f eye) {
    const auto ramp = ramp_along_x();
    const float face = float(kRampLength - 1);
    for (Interpolation interpolation :
         {Interpolation::Nearest, Interpolation::Linear, Interpolation::Cubic})
        for (bool packets : {true, false}) {
            SCOPED_TRACE(testing::Message() << to_string(interpolation)
                                            << (packets ? ", packets" : ", scalar"));
            const Scene scene = mip_from(eye, interpolation);
            RenderOptions options;
            options.mip_values = true;  // the maxima themselves, in red
            options.packets = packets;
            const Image image = render(ramp, scene, options);
            const Camera camera(resolve_scene(scene, *ramp).view,
                                Vec3f(float(kRampLength - 1), 15.f, 15.f), 48, 48);
            int crossing = 0;
            for (int y = 0; y < 48; ++y)
                for (int x = 0; x < 48; ++x) {
                    const Ray r = camera.ray(float(x), float(y));
                    const Vec3f at =
                        r.origin + r.direction * ((face - r.origin.x) / r.direction.x);
                    // A margin of a hundredth of a voxel against rounding at the edges.
                    if (!(at.y > 0.01f && at.y < 14.99f && at.z > 0.01f && at.z < 14.99f))
                        continue;
                    ++crossing;
                    ASSERT_NEAR(image.at(x, y).r, 255.f, 1e-3f) << x << "," << y;
                }
            EXPECT_GT(crossing, 400);
        }
}

TEST(Mip, SamplesTheExitFaceAlongTheRamp) {
    expect_the_ramp_top_where_rays_cross_its_face({-40.f, 7.5f, 7.5f});
}

TEST(Mip, SamplesTheEntryFaceAgainstTheRamp) {
    expect_the_ramp_top_where_rays_cross_its_face({110.f, 7.5f, 7.5f});
}

TEST(Mip, SamplesTheFaceOnAnObliqueView) {
    expect_the_ramp_top_where_rays_cross_its_face({-40.f, 20.f, 16.f});
}

}  // namespace
}  // namespace volvis
