#include "volvis/render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "volvis/render/camera.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/ct_phantom.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

Volume field_volume(Vec3i dims, const std::function<float(int, int, int)>& f,
                    Vec3f spacing = {1, 1, 1}) {
    Volume v(dims, VoxelType::Float32, spacing);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                v.data<float>()[v.index(x, y, z)] = f(x, y, z);
    v.update_range();
    return v;
}

// An orthographic view along +y from the plane y = -5, centred on the volume.
Scene view_along_y(Vec3i dims, int size) {
    Scene scene;
    Vec3f c = Vec3f(dims - Vec3i(1, 1, 1)) * 0.5f;
    scene.view.look_at = LookAt{{c.x, -5.f, c.z}, c, {0, 0, 1}};
    scene.image.width = scene.image.height = size;
    scene.shading.model = ShadingModel::None;
    return scene;
}

TransferFunction1D constant_opacity(float lo, float hi, float alpha) {
    return TransferFunction1D({{lo, {1, 1, 1, alpha}}, {hi, {1, 1, 1, alpha}}});
}

TEST(Render, MipFindsTheKnownMaximumAlongEachRay) {
    // Along y the field is zero except on the plateau y in [10, 12], where it is 10 + x +
    // z: every ray's maximum is that value at the ray's (x, z), whatever the sample
    // offsets.
    Vec3i dims{21, 30, 17};
    FrameCache data(
        std::make_shared<const Volume>(field_volume(dims, [](int x, int y, int z) {
            return y >= 10 && y <= 12 ? 10.f + float(x) + float(z) : 0.f;
        })));
    Scene scene = view_along_y(dims, 48);
    scene.mode = RenderMode::Mip;
    Image image = data.render(scene);
    Scene resolved = resolve_scene(scene, data.volume());
    Camera camera(resolved.view, Vec3f(dims - Vec3i(1, 1, 1)), 48, 48);
    float max_value = 10.f + 20.f + 16.f;
    int checked = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
            Ray r = camera.ray(float(x), float(y));
            if (r.origin.x < 0 || r.origin.x > 20 || r.origin.z < 0 || r.origin.z > 16)
                continue;
            float expected = (10.f + r.origin.x + r.origin.z) / max_value;
            EXPECT_NEAR(image.at(x, y).r, expected, 1e-4f) << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 400);  // the 20 x 16 voxel footprint at 0.8 voxels per pixel
}

TEST(Render, MipStepsOverDimMatterInFrontOfItsMaximum) {
    // Seen along y: faint noise up to y = 27, a slab of 200 for y in [28, 36) and zero
    // behind it, and one voxel of 300 in a corner, so that no ray reaches the volume's
    // maximum and closes early. Front to back, every noisy brick could raise the
    // running maximum; a ray's own sample in the slab bounds its maximum from below, so
    // none of them can matter and the packets step over the noise. The image and the
    // depths are those of a plain march.
    Vec3i dims{40, 64, 40};
    FrameCache data(
        std::make_shared<const Volume>(field_volume(dims, [](int x, int y, int z) {
            if (x == 0 && y == 63 && z == 0) return 300.f;
            if (y >= 28) return y < 36 ? 200.f : 0.f;
            return float((x * 7 + y * 13 + z * 5) % 11);
        })));
    Scene scene = view_along_y(dims, 64);
    scene.mode = RenderMode::Mip;
    RenderOptions on, off;
    on.depth = off.depth = true;
    off.empty_space_skipping = false;
    RenderStats skipped, marched;
    Image a = data.render(scene, on, &skipped), b = data.render(scene, off, &marched);
    ASSERT_EQ(a.pixels(), b.pixels());
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.depth(x, y), b.depth(x, y));
    // Marched: 64 samples per ray. Skipped: the slab's two bricks of 8 cells (16
    // samples) and a sample for the bound, 28 more if the noise were sampled.
    ASSERT_GT(marched.rays, 800u);
    EXPECT_GE(marched.samples, 64 * marched.rays);
    EXPECT_LT(skipped.samples, 24 * skipped.rays);
}

TEST(Render, CompositingAHomogeneousSlabGivesOneMinusOneMinusAlphaToTheN) {
    // 41 voxels deep along y, seen from y = -5: samples at t = 5, 6, ..., 45, so n = 41.
    Vec3i dims{9, 41, 9};
    FrameCache data(std::make_shared<const Volume>(
        field_volume(dims, [](int, int, int) { return 1.f; })));
    Scene scene = view_along_y(dims, 16);
    scene.transfer_function = constant_opacity(0.f, 2.f, 0.05f);
    scene.sampling.early_termination = 1.f;
    RenderStats stats;
    Image image = data.render(scene, {}, &stats);
    float expected = 1.f - std::pow(1.f - 0.05f, 41.f);
    EXPECT_NEAR(image.at(8, 8).a, expected, 1e-5f);
    EXPECT_NEAR(image.at(8, 8).r, expected, 1e-5f);  // white, premultiplied
    EXPECT_EQ(stats.samples, stats.rays * 41);

    // Half the step: 81 samples of the corrected opacity 1 - (1 - a)^0.5, which is the
    // same optical depth up to the half step more that the extra sample covers.
    scene.sampling.step = 0.5f;
    Image fine = data.render(scene, {}, &stats);
    float expected_fine = 1.f - std::pow(1.f - 0.05f, 40.5f);
    EXPECT_NEAR(fine.at(8, 8).a, expected_fine, 1e-5f);
    EXPECT_NEAR(fine.at(8, 8).a, image.at(8, 8).a, 0.005f);
    EXPECT_EQ(stats.samples, stats.rays * 81);
}

TEST(Render, CompositingStepsOverTheClearCellsOfVisibleBricks) {
    // A bright plane x = X along the rays, which composite it in a few samples; the
    // transfer function shows only values above 100. Bricks of 4^3 cells read one voxel
    // beyond their cells: the plane x = 9 makes the bricks of cells 4..7 visible as well
    // as those of 8..11, the plane x = 10 only the latter, yet only the cells with the
    // plane at a corner (x in [X - 1, X + 1)) can show anything in either case. The first
    // frame of a classification steps by bricks alone, and the rays beside the plane in
    // visible bricks sample their whole length (x = 9 costs 2.3 times what x = 10 does);
    // from the second frame on the cell masks keep them from sampling, so both planes
    // cost about the same (1.2 times) and far less. Every image is that of the plain march.
    const Vec3i dims{33, 33, 33};
    struct Samples {
        double bricks, cells;
    };
    auto samples_with_plane_at = [&](int plane) {
        FrameCache data(std::make_shared<const Volume>(field_volume(
            dims, [plane](int x, int, int) { return x == plane ? 200.f : 0.f; })));
        Scene scene = view_along_y(dims, 96);
        scene.view.zoom = 2.f;
        // The cell masks are the packets', which pre-integrated segments do not take.
        scene.sampling.no_preintegration = true;
        scene.transfer_function = TransferFunction1D({{0.f, {1, 1, 1, 0}},
                                                      {100.f, {1, 1, 1, 0}},
                                                      {101.f, {1, 1, 1, 0.5f}},
                                                      {200.f, {1, 1, 1, 0.5f}}});
        RenderOptions off;
        off.empty_space_skipping = false;
        RenderStats bricks, cells, marched;
        Image first = data.render(scene, {}, &bricks),
              second = data.render(scene, {}, &cells),
              plain = data.render(scene, off, &marched);
        EXPECT_EQ(first.pixels(), plain.pixels()) << plane;
        EXPECT_EQ(second.pixels(), plain.pixels()) << plane;
        EXPECT_GT(cells.samples, 0u);
        EXPECT_LT(double(cells.samples), 0.5 * double(bricks.samples)) << plane;
        return Samples{double(bricks.samples), double(cells.samples)};
    };
    const Samples near = samples_with_plane_at(9), far = samples_with_plane_at(10);
    EXPECT_GT(near.bricks, 2.0 * far.bricks);
    EXPECT_LT(near.cells, 1.3 * far.cells);
}

// Shaded compositing queues the samples that only some lanes of a packet take and
// shades them sixteen at a time, whichever lanes they come from; each must still reach
// its own pixel, in its turn. A silhouette enhancement of factor 1 (k_sc = 1, k_ss = 0)
// leaves every opacity as it is but makes packets shade every sample lane by lane as it
// is taken: the two images agree to the rounding of their gradients (lane by lane they
// are read from the precomputed field).
TEST(Render, QueuedShadingAddsEachSampleToItsOwnPixel) {
    FrameCache data(std::make_shared<const Volume>(make_ct_like(64)));
    Scene scene;
    scene.mode = RenderMode::Composite;
    scene.shading.model = ShadingModel::Phong;
    scene.image.width = scene.image.height = 64;
    scene.view.azimuth = 37.f, scene.view.elevation = 21.f;
    // Faint skin over opaque bone: rays take some samples of a packet and not others.
    scene.transfer_function = ct_transfer_function(50.f, 150.f, 255.f);
    const Image queued = data.render(scene);
    scene.shading.silhouette = {true, 1.f, 0.f, 1.f};
    const Image at_once = data.render(scene);
    int seen = 0;
    for (int y = 0; y < queued.height(); ++y)
        for (int x = 0; x < queued.width(); ++x) {
            const Rgba a = queued.at(x, y), b = at_once.at(x, y);
            EXPECT_NEAR(a.r, b.r, 1e-4f) << x << "," << y;
            EXPECT_NEAR(a.g, b.g, 1e-4f) << x << "," << y;
            EXPECT_NEAR(a.b, b.b, 1e-4f) << x << "," << y;
            EXPECT_NEAR(a.a, b.a, 1e-5f) << x << "," << y;
            seen += a.a > 0.1f;
        }
    EXPECT_GT(seen, 500);  // the head covers a sixth of the image
}

TEST(Render, IsosurfacesReconstructOnlyTheCellsThatCanReachTheIsoValue) {
    // A bright plane x = 9 along the rays, iso value 100: the bricks of cells 4..11 can
    // reach the iso value (they read beyond their cells), and of their cells those that
    // read voxel 9. The first frame of a classification reconstructs every sample
    // of the rays in those bricks; from the second frame on the cells' codes give the
    // signs of the samples in the cells wholly below the iso value. Every image, and
    // every depth, is that of the plain march.
    const Vec3i dims{33, 33, 33};
    FrameCache data(std::make_shared<const Volume>(
        field_volume(dims, [](int x, int, int) { return x == 9 ? 200.f : 0.f; })));
    for (Interpolation filter : {Interpolation::Linear, Interpolation::Cubic}) {
        Scene scene = view_along_y(dims, 96);
        scene.view.zoom = 2.f;
        scene.mode = RenderMode::Isosurface;
        scene.iso.value = 100.f;
        scene.sampling.interpolation = filter;
        RenderOptions on, off;
        on.depth = off.depth = true;
        off.empty_space_skipping = false;
        RenderStats bricks, cells, marched;
        Image first = data.render(scene, on, &bricks),
              second = data.render(scene, on, &cells),
              plain = data.render(scene, off, &marched);
        for (const Image* image : {&first, &second}) {
            ASSERT_EQ(image->pixels(), plain.pixels());
            for (int y = 0; y < plain.height(); ++y)
                for (int x = 0; x < plain.width(); ++x)
                    ASSERT_EQ(image->depth(x, y), plain.depth(x, y)) << x << "," << y;
        }
        // Of the 8 cells across those bricks, 2 read voxel 9 tri-linearly (x in [8,
        // 10)), 4 tri-cubically (one voxel more on either side): the rays in the others
        // reconstruct nothing.
        const double spanning = filter == Interpolation::Linear ? 2.0 : 4.0;
        EXPECT_GT(cells.samples, 0u);
        EXPECT_LE(double(cells.samples),
                  (spanning / 8.0 + 0.05) * double(bricks.samples));
        EXPECT_LT(bricks.samples, marched.samples);
    }
}

TEST(Render, EarlyRayTerminationStopsAtTheThreshold) {
    Vec3i dims{9, 41, 9};
    FrameCache data(std::make_shared<const Volume>(
        field_volume(dims, [](int, int, int) { return 1.f; })));
    Scene scene = view_along_y(dims, 16);
    scene.transfer_function = constant_opacity(0.f, 2.f, 0.5f);
    scene.sampling.early_termination = 0.9f;
    RenderStats stats;
    Image image = data.render(scene, {}, &stats);
    // 1 - 0.5^k first reaches 0.9 at k = 4.
    EXPECT_FLOAT_EQ(image.at(8, 8).a, 0.9375f);
    EXPECT_EQ(stats.samples, stats.rays * 4);
}

TEST(Render, IsosurfaceOfASquaredDistanceFieldLiesOnTheSphere) {
    // |p - c|^2 is quadratic, which the Keys kernel with a = -1/2 reconstructs exactly,
    // so the only error left is the bisection's.
    int n = 48;
    float c = float(n - 1) / 2.f, radius = 15.f;
    FrameCache data(
        std::make_shared<const Volume>(field_volume({n, n, n}, [c](int x, int y, int z) {
            float dx = float(x) - c, dy = float(y) - c, dz = float(z) - c;
            return dx * dx + dy * dy + dz * dz;
        })));
    Scene scene;
    scene.mode = RenderMode::Isosurface;
    scene.iso.value = radius * radius;
    scene.sampling.interpolation = Interpolation::Cubic;
    scene.sampling.cubic_a = -0.5f;
    scene.view.azimuth = 30.f;
    scene.view.elevation = 20.f;
    scene.image.width = scene.image.height = 64;
    RenderOptions options;
    options.depth = true;
    Image image = data.render(scene, options);
    Scene resolved = resolve_scene(scene, data.volume());
    Camera camera(resolved.view, Vec3f(float(n - 1), float(n - 1), float(n - 1)), 64, 64);
    int hits = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            if (!std::isfinite(image.depth(x, y))) continue;
            Ray r = camera.ray(float(x), float(y));
            Vec3f p = r.origin + r.direction * image.depth(x, y);
            EXPECT_NEAR(length(p - Vec3f(c, c, c)), radius, 0.01f);
            EXPECT_EQ(image.at(x, y).a, 1.f);
            ++hits;
        }
    // The sphere covers pi r^2 of the (diagonal-wide) view.
    float pixel = length(Vec3f(float(n - 1), float(n - 1), float(n - 1))) / 64.f;
    EXPECT_NEAR(float(hits), 3.14159f * radius * radius / (pixel * pixel), 40.f);
}

TEST(Render, IsosurfaceOfTheBuiltinSphereWithTrilinearSampling) {
    // The distance field is not tri-linear, so reconstruction adds an error of at most
    // about h^2 / (8 r) per axis on top of the bisection tolerance.
    FrameCache data(std::make_shared<const Volume>(make_sphere(64)));
    Scene scene;
    scene.mode = RenderMode::Isosurface;
    scene.iso.value = 20.f;
    scene.image.width = scene.image.height = 48;
    RenderOptions options;
    options.depth = true;
    Image image = data.render(scene, options);
    Camera camera(resolve_scene(scene, data.volume()).view, Vec3f(63, 63, 63), 48, 48);
    int hits = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
            if (!std::isfinite(image.depth(x, y))) continue;
            Ray r = camera.ray(float(x), float(y));
            Vec3f p = r.origin + r.direction * image.depth(x, y);
            EXPECT_NEAR(length(p - Vec3f(31.5f, 31.5f, 31.5f)), 20.f,
                        0.01f + 3.f / (8.f * 20.f));
            ++hits;
        }
    EXPECT_GT(hits, 100);
}

TEST(Render, UnshadedIsosurfaceIsTheFlatIsoColour) {
    FrameCache data(std::make_shared<const Volume>(make_sphere(32)));
    Scene scene;
    scene.mode = RenderMode::Isosurface;
    scene.iso.value = 10.f;
    scene.iso.color = {0.2f, 0.4f, 0.8f};
    scene.shading.model = ShadingModel::None;
    scene.image.width = scene.image.height = 24;
    Image image = data.render(scene);
    int hits = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
            Rgba c = image.at(x, y);
            if (c.a == 0.f) continue;
            EXPECT_EQ(c.r, 0.2f);
            EXPECT_EQ(c.g, 0.4f);
            EXPECT_EQ(c.b, 0.8f);
            EXPECT_EQ(c.a, 1.f);
            ++hits;
        }
    EXPECT_GT(hits, 50);
}

TEST(Render, SlicerShowsTheCentralPlane) {
    // Looking along y, the slicer shows the plane y = centre: grey = x / (dims.x - 1).
    Vec3i dims{11, 9, 11};
    FrameCache data(std::make_shared<const Volume>(
        field_volume(dims, [](int x, int, int) { return float(x); })));
    Scene scene = view_along_y(dims, 32);
    scene.mode = RenderMode::Slicer;
    Image image = data.render(scene);
    Camera camera(resolve_scene(scene, data.volume()).view, Vec3f(10, 8, 10), 32, 32);
    for (int x = 0; x < 32; ++x) {
        Ray r = camera.ray(float(x), 16.f);
        if (r.origin.x < 0 || r.origin.x > 10) {
            EXPECT_EQ(image.at(x, 16).a, 0.f);
            continue;
        }
        EXPECT_NEAR(image.at(x, 16).r, r.origin.x / 10.f, 1e-4f);
        EXPECT_EQ(image.at(x, 16).a, 1.f);
    }
}

TEST(Render, AnisotropicSpacingStretchesTheVolume) {
    // A cube of voxels with 1:1:2 spacing is twice as tall as it is wide on screen.
    Vec3i dims{21, 21, 21};
    FrameCache data(std::make_shared<const Volume>(
        field_volume(dims, [](int, int, int) { return 1.f; }, {1, 1, 2})));
    Scene scene;
    scene.mode = RenderMode::Slicer;
    scene.image.width = scene.image.height = 100;
    Image image = data.render(scene);
    int wide = 0, tall = 0;
    for (int i = 0; i < 100; ++i) {
        wide += image.at(i, 50).a > 0.f;
        tall += image.at(50, i).a > 0.f;
    }
    EXPECT_NEAR(float(tall) / float(wide), 2.f, 0.1f);
}

TEST(Render, SameImageForOneAndTwoThreads) {
    FrameCache data(std::make_shared<const Volume>(make_marschner_lobb(41)));
    for (RenderMode mode : {RenderMode::Slicer, RenderMode::Mip, RenderMode::Composite,
                            RenderMode::Isosurface, RenderMode::TransferFunction2D}) {
        Scene scene;
        scene.mode = mode;
        scene.sampling.jitter = true;
        scene.view.azimuth = 33.f;
        scene.image.width = 80, scene.image.height = 70;
        RenderOptions one, two;
        one.threads = 1;
        two.threads = 2;
        Image a = data.render(scene, one), b = data.render(scene, two);
        ASSERT_EQ(a.pixels().size(), b.pixels().size());
        for (std::size_t i = 0; i < a.pixels().size(); ++i)
            ASSERT_EQ(a.pixels()[i], b.pixels()[i])
                << "mode " << to_string(mode) << " pixel " << i;
    }
}

TEST(Render, CancelledFrameStopsEarly) {
    FrameCache data(std::make_shared<const Volume>(make_marschner_lobb(41)));
    std::atomic<bool> cancel{true};
    RenderOptions options;
    options.cancel = &cancel;
    RenderStats stats;
    Image image = data.render(Scene{}, options, &stats);
    EXPECT_TRUE(stats.cancelled);
    EXPECT_EQ(stats.rays, 0u);
    // No tile was traced, and no pixel is left unwritten.
    for (const Rgba& p : image.pixels()) ASSERT_EQ(p, Rgba{});
}

}  // namespace
}  // namespace volvis
