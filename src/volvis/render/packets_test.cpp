// The packet integrators against their scalar references, and the 64-bit offsets that
// volumes past 2^31 voxels take against the 32-bit ones and against truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <tuple>

#include "test_support.h"
#include "volvis/render/camera.h"
#include "volvis/render/renderer.h"
#include "volvis/sample/filters.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis {
namespace {

using ModeAndFilter = std::tuple<RenderMode, Interpolation, ShadingModel>;

Scene scene_of(const ModeAndFilter& p, const Volume& volume) {
    Scene scene;
    std::tie(scene.mode, scene.sampling.interpolation, scene.shading.model) = p;
    scene.view.azimuth = 30.f, scene.view.elevation = 20.f;
    scene.image.width = scene.image.height = 64;
    scene.sampling.early_termination = 1.f;
    scene.sampling.preintegration = false;  // PreintegratedPackets
    scene.transfer_function = transfer_function_preset("ct-bone", volume.range());
    scene.iso.value = 0.45f * volume.range().max;
    return scene;
}

const std::shared_ptr<const Volume>& ct_like() {
    static const auto volume = std::make_shared<const Volume>(make_ct_like(64));
    return volume;
}

// The largest difference of a channel between two images, in 1/255 steps, and the
// fraction of the channels that differ by more than one step.
struct ImageDifference {
    int largest = 0;
    double off_by_more_than_one = 0.0;
};
ImageDifference difference(const Image& a, const Image& b) {
    const std::vector<std::uint8_t> x = a.to_rgba8({0, 0, 0, 1}),
                                    y = b.to_rgba8({0, 0, 0, 1});
    ImageDifference d;
    std::size_t more = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const int step = std::abs(int(x[i]) - int(y[i]));
        d.largest = std::max(d.largest, step);
        more += step > 1;
    }
    d.off_by_more_than_one = double(more) / double(x.size());
    return d;
}

class Packets : public ::testing::TestWithParam<ModeAndFilter> {};

// A packet's samples lie where its rays' own samples lie and are reconstructed alike
// but for the order of the filters' multiply-adds: the images agree but where a
// sample's rounding crosses a nearest-neighbour boundary or the iso value.
TEST_P(Packets, MatchTheScalarReference) {
    const Scene scene = scene_of(GetParam(), *ct_like());
    RenderOptions scalar;
    scalar.packets = false;
    const ImageDifference d =
        difference(render(ct_like(), scene), render(ct_like(), scene, scalar));
    EXPECT_LE(d.off_by_more_than_one, 0.002) << "largest " << d.largest;
}

// 64-bit offsets address the same voxels as 32-bit ones.
TEST_P(Packets, TakeTheSameImageWithWideOffsets) {
    const Scene scene = scene_of(GetParam(), *ct_like());
    RenderOptions wide;
    wide.wide_offsets = true;
    EXPECT_EQ(render(ct_like(), scene).pixels(), render(ct_like(), scene, wide).pixels());
}

std::string name_of(const ::testing::TestParamInfo<ModeAndFilter>& info) {
    const auto [mode, filter, shading] = info.param;
    return std::string(to_string(mode)) + "_" + std::string(to_string(filter)) + "_" +
           std::string(to_string(shading));
}

INSTANTIATE_TEST_SUITE_P(
    Modes, Packets,
    ::testing::Values(
        ModeAndFilter{RenderMode::Mip, Interpolation::Nearest, ShadingModel::None},
        ModeAndFilter{RenderMode::Mip, Interpolation::Linear, ShadingModel::None},
        ModeAndFilter{RenderMode::Mip, Interpolation::Cubic, ShadingModel::None},
        ModeAndFilter{RenderMode::Composite, Interpolation::Nearest, ShadingModel::None},
        ModeAndFilter{RenderMode::Composite, Interpolation::Linear, ShadingModel::None},
        ModeAndFilter{RenderMode::Composite, Interpolation::Linear, ShadingModel::Phong},
        ModeAndFilter{RenderMode::Composite, Interpolation::Cubic, ShadingModel::Gooch},
        ModeAndFilter{RenderMode::Isosurface, Interpolation::Nearest,
                      ShadingModel::Phong},
        ModeAndFilter{RenderMode::Isosurface, Interpolation::Linear, ShadingModel::Phong},
        ModeAndFilter{RenderMode::Isosurface, Interpolation::Cubic, ShadingModel::None}),
    name_of);

// Pre-integrated compositing's packets against its scalar form: segments shaded at
// their middles, with an opacity enhancement (which packets modulate lane by lane),
// jittered, and cropped (segments that start at a cut).
struct PreintegratedCase {
    const char* name;
    Interpolation interpolation;
    ShadingModel shading;
    bool boundary = false, jitter = false, crop = false;
};

class PreintegratedPackets : public ::testing::TestWithParam<PreintegratedCase> {};

TEST_P(PreintegratedPackets, MatchTheScalarReference) {
    const PreintegratedCase& c = GetParam();
    Scene scene =
        scene_of({RenderMode::Composite, c.interpolation, c.shading}, *ct_like());
    scene.sampling.preintegration = true;
    scene.sampling.jitter = c.jitter;
    scene.shading.boundary.enabled = c.boundary;
    if (c.crop) scene.clip.crop = CropBox{{10.f, 5.f, 12.f}, {50.f, 40.f, 52.f}};
    RenderOptions scalar;
    scalar.packets = false;
    const ImageDifference d =
        difference(render(ct_like(), scene), render(ct_like(), scene, scalar));
    EXPECT_LE(d.off_by_more_than_one, 0.002) << "largest " << d.largest;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PreintegratedPackets,
    ::testing::Values(
        PreintegratedCase{"Linear", Interpolation::Linear, ShadingModel::None},
        PreintegratedCase{"NearestJittered", Interpolation::Nearest, ShadingModel::None,
                          false, true},
        PreintegratedCase{"LinearPhong", Interpolation::Linear, ShadingModel::Phong},
        PreintegratedCase{"CubicGooch", Interpolation::Cubic, ShadingModel::Gooch},
        PreintegratedCase{"LinearPhongBoundary", Interpolation::Linear,
                          ShadingModel::Phong, true},
        PreintegratedCase{"LinearPhongCropped", Interpolation::Linear,
                          ShadingModel::Phong, false, false, true}),
    [](const auto& info) { return std::string(info.param.name); });

// The slicer's packets set up the rays of sixteen pixels at once with the arithmetic of
// one ray's, and sample each lane as a single ray does: the images are the same to the
// bit, whatever the filter, the camera and the cuts (and an image whose size leaves
// blocks of pixels part-filled).
TEST(SlicerPackets, TakeTheScalarSlicersImage) {
    for (Interpolation filter :
         {Interpolation::Nearest, Interpolation::Linear, Interpolation::Cubic})
        for (bool perspective : {false, true}) {
            Scene scene =
                scene_of({RenderMode::Slicer, filter, ShadingModel::None}, *ct_like());
            scene.image.width = 61, scene.image.height = 47;
            scene.view.azimuth = 200.f, scene.view.elevation = -40.f;
            if (perspective) scene.view.projection = Projection::Perspective;
            scene.clip.planes = {ClipPlane{{1.f, 0.3f, 0.f}, 45.f}};
            scene.clip.crop = CropBox{{4.f, 2.f, 3.f}, {60.f, 55.f, 50.f}};
            scene.slicer.use_transfer_function = perspective;
            RenderOptions scalar;
            scalar.packets = false;
            const Image packets = render(ct_like(), scene);
            // The slice shows the phantom, and the cuts leave part of it.
            const auto shown =
                std::count_if(packets.pixels().begin(), packets.pixels().end(),
                              [](const Rgba& c) { return c.a > 0.f; });
            EXPECT_GT(shown, 100);
            EXPECT_LT(shown, 61 * 47);
            EXPECT_EQ(packets.pixels(), render(ct_like(), scene, scalar).pixels())
                << to_string(filter) << (perspective ? ", perspective" : "");
        }
}

// A volume whose last voxels lie more than 2^31 past its first (2048 x 2048 x 513
// bytes), zero but for a box of 255 near its far end, seen along +y: where a pixel's ray
// crosses the box its maximum is 255, elsewhere 0. Pixels whose ray passes within a
// voxel of the box's faces are left out.
TEST(Packets, RenderAVolumePast32BitOffsetsAsTruthHasIt) {
    // Building the accelerator of 2 GiB of voxels takes minutes under AddressSanitizer;
    // there TakeTheSameImageWithWideOffsets checks the 64-bit offsets' loads.
    if (testing::kAddressSanitizer) GTEST_SKIP() << "2 GiB of voxels under ASan";
    const Vec3i dims{2048, 2048, 513};
    ASSERT_FALSE(packet_offsets_fit(dims));
    auto volume = std::make_shared<Volume>(dims, VoxelType::UInt8);
    const Vec3i lo{900, 300, 450}, hi{1300, 1700, 500};  // the box, [lo, hi)
    for (int z = lo.z; z < hi.z; ++z)
        for (int y = lo.y; y < hi.y; ++y)
            std::fill_n(volume->data<std::uint8_t>() + volume->index(lo.x, y, z),
                        hi.x - lo.x, std::uint8_t(255));
    volume->update_range();
    Scene scene;
    scene.mode = RenderMode::Mip;
    scene.sampling.interpolation = Interpolation::Nearest;
    scene.image.width = scene.image.height = 96;
    const Vec3f extent = Vec3f(dims - Vec3i(1, 1, 1));
    const Image image = render(volume, scene);
    const Camera camera(resolve_scene(scene, *volume).view, extent, 96, 96);
    int inside = 0, outside = 0;
    for (int py = 0; py < 96; ++py)
        for (int px = 0; px < 96; ++px) {
            const Ray ray = camera.ray(float(px), float(py));
            const float x = ray.origin.x, z = ray.origin.z;
            auto within = [](float c, float a, float b) { return c > a && c < b; };
            const float r = image.at(px, py).r;
            if (within(x, lo.x + 0.5f, hi.x - 1.5f) &&
                within(z, lo.z + 0.5f, hi.z - 1.5f)) {
                EXPECT_EQ(r, 1.f) << px << ", " << py;
                ++inside;
            } else if (!within(x, lo.x - 1.5f, hi.x + 0.5f) ||
                       !within(z, lo.z - 1.5f, hi.z + 0.5f)) {
                EXPECT_EQ(r, 0.f) << px << ", " << py;
                ++outside;
            }
        }
    EXPECT_GT(inside, 20);
    EXPECT_GT(outside, 5000);
}

}  // namespace
}  // namespace volvis
