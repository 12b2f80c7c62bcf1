// Pre-integrated compositing on real volumes: at a step of one voxel it must come much
// closer to a finely sampled reference than sampling alone does (the wood grain of thin
// features), and at a fine step both classifications agree.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/render/renderer.h"

namespace volvis {
namespace {

FrameCache& nucleon() {
    static FrameCache data(std::make_shared<const Volume>(
        io::read_volume(testing::dataset_path("voreen/nucleon.dat"))));
    return data;
}

FrameCache& ct_head() {
    static FrameCache data(std::make_shared<const Volume>(testing::read_ct_head()));
    return data;
}

// The peak signal-to-noise ratio of the colours of two 8-bit images, in dB.
double psnr(const Image& a, const Image& b) {
    const Rgba black{0.f, 0.f, 0.f, 1.f};
    const std::vector<std::uint8_t> pa = a.to_rgba8(black), pb = b.to_rgba8(black);
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = double(pa[i]) - double(pb[i]);
        sum += d * d, ++n;
    }
    const double mse = sum / double(n);
    return mse == 0.0 ? INFINITY : 10.0 * std::log10(255.0 * 255.0 / mse);
}

struct Case {
    const char* name;
    FrameCache& (*data)();
    Scene scene;
};

// A thin shell: opacity only within a narrow band of values, which a ray at a step of
// one voxel crosses between two samples more often than not (the wood grain).
TransferFunction1D thin_shell(float centre, float half_width, Rgb c, float opacity) {
    const Rgba clear{c.r, c.g, c.b, 0.f}, shell{c.r, c.g, c.b, opacity};
    return TransferFunction1D({{centre - 10.f * half_width, clear},
                               {centre - half_width, clear},
                               {centre, shell},
                               {centre + half_width, clear},
                               {centre + 10.f * half_width, clear}});
}

Scene nucleon_scene() {
    Scene scene;
    scene.image.width = scene.image.height = 160;
    scene.view.azimuth = 30.f, scene.view.elevation = 20.f;
    scene.transfer_function = thin_shell(125.f, 5.f, {1.f, 0.8f, 0.3f}, 0.9f);
    return scene;
}

Scene ct_head_scene() {
    Scene scene;
    scene.image.width = scene.image.height = 192;
    scene.view.roll = 180.f, scene.view.azimuth = 40.f;
    scene.transfer_function = thin_shell(1200.f, 50.f, {1.f, 0.9f, 0.8f}, 0.8f);
    return scene;
}

class PreintegratedCompositing : public ::testing::TestWithParam<int> {
  protected:
    Case test_case() const {
        if (GetParam() == 0) return {"nucleon", nucleon, nucleon_scene()};
        return {"CT head", ct_head, ct_head_scene()};
    }
};

Image render_at(FrameCache& data, Scene scene, float step, bool preintegrated) {
    scene.sampling.step = step;
    scene.sampling.preintegration = preintegrated;
    return data.render(scene);
}

TEST_P(PreintegratedCompositing, StepOneComesCloseToAFineStep) {
    VOLVIS_REQUIRE_DATASETS();
    const Case c = test_case();
    FrameCache& data = c.data();
    const Image reference = render_at(data, c.scene, 0.1f, false);
    const double plain = psnr(render_at(data, c.scene, 1.f, false), reference);
    const double preintegrated = psnr(render_at(data, c.scene, 1.f, true), reference);
    EXPECT_GE(preintegrated, plain + 8.0)
        << c.name << ": plain " << plain << " dB, pre-integrated " << preintegrated
        << " dB";
}

TEST_P(PreintegratedCompositing, AgreesWithSamplingAtAFineStep) {
    VOLVIS_REQUIRE_DATASETS();
    const Case c = test_case();
    FrameCache& data = c.data();
    EXPECT_GE(
        psnr(render_at(data, c.scene, 0.1f, true), render_at(data, c.scene, 0.1f, false)),
        40.0)
        << c.name;
}

INSTANTIATE_TEST_SUITE_P(Datasets, PreintegratedCompositing, ::testing::Values(0, 1),
                         [](const auto& info) {
                             return std::string(info.param == 0 ? "Nucleon" : "CtHead");
                         });

// A ramp along y, value = y in voxels, seen along +y: each ray crosses a thin band of
// opacity, a tent of peak p and half width w about the value c, whose optical depth is
// the integral of -ln(1 - a(v)) over it, (2 w / p) ((1 - p) ln(1 - p) + p), wherever
// the band lies between the samples. The segments are exact for a linear ramp (up to
// the table's interpolation), so every band must come out with that opacity: also
// those between a brick's last sample and the first of a clear brick behind it, where
// a segment ends in empty space. The scene sets nothing but the transfer function:
// compositing pre-integrates by default. Sampled alone, the bands that fall between
// samples are missed (or, where a sample lands on a peak, too opaque).
TEST(PreintegratedCompositing, ThinBandsOnARampTakeTheirWholeOpacityByDefault) {
    constexpr int kSide = 48;
    auto volume =
        std::make_shared<Volume>(Vec3i{kSide, kSide, kSide}, VoxelType::Float32);
    float* voxels = volume->data<float>();
    for (int z = 0; z < kSide; ++z)
        for (int y = 0; y < kSide; ++y)
            for (int x = 0; x < kSide; ++x) voxels[volume->index(x, y, z)] = float(y);
    volume->update_range();
    FrameCache data(volume);
    constexpr float kPeak = 0.5f, kHalfWidth = 0.4f;
    const double depth =
        2.0 * kHalfWidth / kPeak * ((1.0 - kPeak) * std::log(1.0 - kPeak) + kPeak);
    const float expected = float(1.0 - std::exp(-depth));
    int plain_off = 0;  // bands that sampling alone composites 0.1 off
    for (float centre = 8.05f; centre < 40.f; centre += 0.37f) {
        Scene scene;
        scene.image.width = scene.image.height = 16;
        scene.sampling.early_termination = 1.f;
        const Rgba clear{1.f, 1.f, 1.f, 0.f}, band{1.f, 1.f, 1.f, kPeak};
        scene.transfer_function = TransferFunction1D({{0.f, clear},
                                                      {centre - kHalfWidth, clear},
                                                      {centre, band},
                                                      {centre + kHalfWidth, clear},
                                                      {float(kSide), clear}});
        for (bool packets : {true, false}) {
            RenderOptions options;
            options.packets = packets;
            const Image image = data.render(scene, options);
            // The middle pixels, whose rays cross the whole ramp.
            for (int py = 5; py < 11; ++py)
                for (int px = 5; px < 11; ++px)
                    ASSERT_NEAR(image.at(px, py).a, expected, 0.01f)
                        << "band at " << centre << ", packets " << packets << ", pixel "
                        << px << ", " << py;
        }
        scene.sampling.preintegration = false;
        plain_off += std::abs(data.render(scene).at(8, 8).a - expected) > 0.1f;
    }
    EXPECT_GT(plain_off, 20) << "of 87 bands";
}

// A step in the values along the rays, 0 before the plane y = edge and 200 from it on,
// seen along +y, and a band of opacity about 100: each ray's segment across the step
// crosses the band, between two samples in clear cells at steps above one voxel, with
// the visible cell of the step between them. The packets skip a pair of samples in
// clear cells; the cell codes of visible cells (from the second frame of a
// classification) are dilated for segments that long, so that the segment is kept:
// every image is that of the march without empty-space skipping, and opaque where the
// segment's values run through the band.
TEST(PreintegratedCompositing, ASegmentThroughAVisibleCellBetweenClearOnesIsKept) {
    const Vec3i dims{33, 33, 33};
    for (float step : {1.f, 1.5f, 2.f, 3.f, 4.f})
        for (int edge = 8; edge < 20; ++edge) {
            auto volume = std::make_shared<Volume>(dims, VoxelType::Float32);
            for (int z = 0; z < dims.z; ++z)
                for (int y = 0; y < dims.y; ++y)
                    for (int x = 0; x < dims.x; ++x)
                        volume->data<float>()[volume->index(x, y, z)] =
                            y >= edge ? 200.f : 0.f;
            volume->update_range();
            FrameCache data(volume);
            Scene scene;
            const Vec3f centre = Vec3f(dims - Vec3i(1, 1, 1)) * 0.5f;
            scene.view.look_at = LookAt{{centre.x, -5.f, centre.z}, centre, {0, 0, 1}};
            scene.image.width = scene.image.height = 16;
            scene.shading.model = ShadingModel::None;
            scene.sampling.step = step;
            const Rgba clear{1, 1, 1, 0}, band{1, 1, 1, 0.5f};
            scene.transfer_function = TransferFunction1D({{0.f, clear},
                                                          {70.f, clear},
                                                          {100.f, band},
                                                          {130.f, clear},
                                                          {200.f, clear}});
            RenderOptions marched;
            marched.empty_space_skipping = false;
            const Image plain = data.render(scene, marched);
            EXPECT_GT(plain.at(8, 8).a, 0.05f) << "step " << step << ", edge " << edge;
            for (int frame = 0; frame < 3; ++frame)
                ASSERT_EQ(data.render(scene).pixels(), plain.pixels())
                    << "step " << step << ", edge " << edge << ", frame " << frame;
        }
}

}  // namespace
}  // namespace volvis
