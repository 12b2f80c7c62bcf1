#include "volvis/viewer/loaded_volume.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "volvis/io/ome_zarr.h"
#include "volvis/render/camera.h"
#include "volvis/util/error.h"
#include "volvis/volume/phantoms.h"

namespace volvis::viewer {
namespace {

TEST(LoadedVolume, ReadsABuiltinAndDerivesItsHistograms) {
    LoadedVolume loaded = load_volume("builtin:sphere:16", {});
    EXPECT_EQ(loaded.name, "builtin:sphere:16");
    EXPECT_EQ(loaded.frames->volume().dims(), (Vec3i{16, 16, 16}));
    EXPECT_EQ(loaded.histogram.bin_count(), kHistogramBins);
    EXPECT_EQ(loaded.histogram.total(), loaded.frames->volume().voxel_count());
    EXPECT_EQ(loaded.joint_histogram.gradient_bins(), kJointGradientBins);
    EXPECT_FLOAT_EQ(loaded.joint_histogram.max_gradient(),
                    loaded.frames->accelerator().gradients()->max_magnitude());
}

TEST(LoadedVolume, DerivesTheDataDrivenPresets) {
    LoadedVolume loaded = load_volume("builtin:ct-like:24", {});
    const DataDrivenPresets expected = data_driven_presets(loaded.frames->volume());
    EXPECT_EQ(loaded.presets.defaults.transfer_function,
              expected.defaults.transfer_function);
    EXPECT_EQ(loaded.presets.defaults.isovalue, expected.defaults.isovalue);
    EXPECT_EQ(loaded.presets.boundaries, expected.boundaries);
}

TEST(LoadedVolume, NonFiniteVoxelsAreMadeFiniteForRendering) {
    // Voxels NaN, 1, +inf, 2, -inf, 3, NaN, 4.
    LoadedVolume loaded =
        load_volume(VOLVIS_SOURCE_DIR "/fuzz/regressions/nan-inf-voxels.nrrd", {});
    const float* voxels = loaded.frames->volume().data<float>();
    const float expected[] = {1.f, 1.f, 4.f, 2.f, 1.f, 3.f, 1.f, 4.f};
    for (int i = 0; i < 8; ++i) EXPECT_EQ(voxels[i], expected[i]) << i;
}

// The mean over pixels and channels of the absolute difference of two images.
double mean_difference(const Image& a, const Image& b) {
    double sum = 0.0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const Rgba p = a.at(x, y), q = b.at(x, y);
            sum += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b) +
                   std::abs(p.a - q.a);
        }
    return sum / (4.0 * a.width() * a.height());
}

// Compositing through translucent shells of the sphere phantom (distance from the
// centre, smooth enough that a 2x2x2 mean stays close to it), turned, cropped and cut.
Scene shells_scene() {
    Scene scene;
    scene.mode = RenderMode::Composite;
    scene.image.width = scene.image.height = 96;
    scene.view.azimuth = 30.f;
    scene.view.elevation = 20.f;
    scene.view.roll = 15.f;
    scene.transfer_function = TransferFunction1D({{0.f, {0.f, 0.f, 0.f, 0.f}},
                                                  {12.f, {1.f, 0.6f, 0.2f, 0.08f}},
                                                  {20.f, {0.2f, 0.6f, 1.f, 0.04f}},
                                                  {28.f, {0.f, 0.f, 0.f, 0.f}}});
    scene.clip.planes = {{{0.f, 0.f, 1.f}, 44.f}};
    scene.clip.crop = CropBox{{4.f, 0.f, 0.f}, {63.f, 63.f, 63.f}};
    return scene;
}

TEST(LoadedVolume, HasACoarseLevelOfHalfTheSizeWithTheSameRange) {
    LoadedVolume loaded = load_volume("builtin:sphere:64", {});
    ASSERT_TRUE(loaded.coarse_frames);
    const Volume& full = loaded.frames->volume();
    const Volume& coarse = loaded.coarse_frames->volume();
    EXPECT_EQ(coarse.dims(), (Vec3i{32, 32, 32}));
    EXPECT_EQ(coarse.spacing(), (Vec3f{2.f, 2.f, 2.f}));
    EXPECT_EQ(coarse.range().min, full.range().min);
    EXPECT_EQ(coarse.range().max, full.range().max);
    EXPECT_EQ(loaded.world_extent, (Vec3f{63.f, 63.f, 63.f}));
    EXPECT_TRUE(loaded.full_resolution);
    // A single slice has no coarse level.
    testing::ScratchDir dir;
    const std::string slice = dir.file("slice.nrrd");
    testing::write_file(slice,
                        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 1\nencoding: "
                        "raw\n\n0123456789abcdef");
    EXPECT_FALSE(load_volume(slice, {}).coarse_frames);
}

TEST(LoadedVolume, TheCoarseLevelRendersTheSameScene) {
    LoadedVolume loaded = load_volume("builtin:sphere:64", {});
    const Scene scene = resolve_scene(shells_scene(), loaded.frames->volume());
    const Image full = loaded.frames->render(scene);
    LevelJob job = level_job(loaded, scene, 1);
    ASSERT_EQ(job.frames, loaded.coarse_frames);
    const Image coarse = job.frames->render(job.scene);
    // A mean difference of 0.0017 (of colour and opacity in [0, 1]), from the 2x2x2 means
    // and their half-voxel offset.
    const double tolerance = 0.005;
    EXPECT_LT(mean_difference(full, coarse), tolerance);
    // The coarse volume rendered with the scene as it is (its own, smaller box framing
    // the camera, opacities per its longer voxel) is off by 0.011.
    const Image unmatched = loaded.coarse_frames->render(scene);
    EXPECT_GT(mean_difference(full, unmatched), tolerance);
    // Level 0 is the scene itself, pixel for pixel.
    LevelJob same = level_job(loaded, scene, 0);
    EXPECT_EQ(same.frames, loaded.frames);
    EXPECT_EQ(same.scene, scene);
}

TEST(LoadedVolume, SceneForLevelKeepsTheCameraAndTheOpacityPerLength) {
    const Scene scene = resolve_scene(shells_scene(), make_sphere(64));
    const Volume coarse(Vec3i{31, 31, 31}, VoxelType::UInt8, {2.f, 2.f, 2.f});
    const Vec3f world{63.f, 63.f, 63.f};
    for (Projection projection : {Projection::Orthographic, Projection::Perspective}) {
        Scene s = scene;
        s.view.projection = projection;
        s.view.zoom = 1.5f;
        const Scene level = scene_for_level(s, world, 1.f, coarse);
        const Camera expected(s.view, world, 96, 96);
        const Camera actual(level.view, Vec3f{60.f, 60.f, 60.f}, 96, 96);
        for (Vec3f p : {Vec3f{0.f, 0.f, 0.f}, Vec3f{63.f, 10.f, 40.f},
                        Vec3f{31.5f, 31.5f, 31.5f}}) {
            std::optional<ImagePoint> e = expected.image_position(p),
                                      a = actual.image_position(p);
            ASSERT_TRUE(e && a);
            EXPECT_NEAR(a->x, e->x, 1e-3f);
            EXPECT_NEAR(a->y, e->y, 1e-3f);
        }
        // Two reference steps of the full resolution let (1 - a)^2 through, as one of
        // the level does.
        const float a = s.transfer_function.points()[1].color.a;
        EXPECT_NEAR(1.f - level.transfer_function.points()[1].color.a,
                    (1.f - a) * (1.f - a), 1e-6f);
    }
}

TEST(LoadedVolume, ALargeStoreOpensAtAPreviewLevelThenAtFullResolution) {
    testing::ScratchDir dir;
    const std::string store = dir.file("sphere.ome.zarr");
    io::write_ome_zarr(make_sphere(128), store, {});
    const std::uint64_t preview_voxels = 64 * 64 * 64;
    EXPECT_EQ(preview_level(store, {}, preview_voxels), 1);
    EXPECT_EQ(preview_level(store, {}, 128 * 128 * 128), std::nullopt);
    EXPECT_EQ(preview_level("builtin:sphere:128", {}, preview_voxels), std::nullopt);

    LoadedVolume preview = load_store_level(store, {}, 1);
    EXPECT_FALSE(preview.full_resolution);
    EXPECT_EQ(preview.frames->volume().dims(), (Vec3i{64, 64, 64}));
    // The store's last level: its coarse level is made as for a volume without a pyramid.
    ASSERT_TRUE(preview.coarse_frames);
    EXPECT_EQ(preview.coarse_frames->volume().dims(), (Vec3i{32, 32, 32}));
    EXPECT_EQ(preview.world_extent, (Vec3f{127.f, 127.f, 127.f}));
    EXPECT_EQ(preview.histogram.total(), 64u * 64u * 64u);

    // The full resolution, or the finest level within the memory budget.
    EXPECT_EQ(load_full_resolution(preview, {})->volume().dims(), (Vec3i{128, 128, 128}));
    io::ReadOptions budget;
    budget.max_memory = 128 * 128 * 128 * sizeof(float) - 1;
    EXPECT_EQ(load_full_resolution(preview, budget)->volume().dims(),
              (Vec3i{64, 64, 64}));
}

TEST(LoadedVolume, ErrorsAreReadVolumesErrors) {
    EXPECT_THROW(load_volume("/no/such/volume.nrrd", {}), Error);
}

}  // namespace
}  // namespace volvis::viewer
