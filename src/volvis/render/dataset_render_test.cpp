// One render per mode of a real CT scan: the image must show something (a renderer that
// silently draws nothing on real data fails here even when the analytic tests pass).
#include <gtest/gtest.h>

#include "test_support.h"
#include "volvis/render/renderer.h"

namespace volvis {
namespace {

FrameCache& ct_head() {
    static FrameCache data(std::make_shared<const Volume>(testing::read_ct_head()));
    return data;
}

// The fraction of pixels whose colour is clearly not the black background.
double lit_fraction(const Image& image) {
    int lit = 0;
    for (const Rgba& p : image.pixels()) lit += (p.r + p.g + p.b) > 0.05f;
    return double(lit) / double(image.pixels().size());
}

class DatasetRender : public ::testing::TestWithParam<RenderMode> {};

TEST_P(DatasetRender, CtHeadIsNotBlank) {
    VOLVIS_REQUIRE_DATASETS();
    Scene scene;
    scene.mode = GetParam();
    scene.image.width = scene.image.height = 96;
    scene.view.roll = 180.f;
    scene.iso.value = 800.f;
    scene.transfer_function =
        transfer_function_preset("ct-bone", ct_head().volume().range());
    TriangleWidget bone;  // the default widget sits above most of this head's bone
    bone.base = 1300.f;
    bone.radius = 500.f;
    bone.opacity = 0.8f;
    scene.transfer_function_2d = TransferFunction2D({bone});
    RenderStats stats;
    Image image = ct_head().render(scene, {}, &stats);
    EXPECT_GT(stats.rays, 2000u);
    // The head covers roughly a third of the view; demand a clear share of it.
    EXPECT_GT(lit_fraction(image), 0.1) << to_string(scene.mode);
}

INSTANTIATE_TEST_SUITE_P(Modes, DatasetRender,
                         ::testing::Values(RenderMode::Slicer, RenderMode::Mip,
                                           RenderMode::Composite, RenderMode::Isosurface,
                                           RenderMode::TransferFunction2D),
                         [](const auto& info) {
                             return std::string(to_string(info.param));
                         });

}  // namespace
}  // namespace volvis
