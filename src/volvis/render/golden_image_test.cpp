// Golden images: one render per mode (and per filter and shading option) of the built-in
// volumes, compared with stored PNGs within a stated tolerance. These guard against
// regressions where no analytic answer exists; the analytic tests are in renderer_test.cpp.
//
// To accept new images after an intended change: VOLVIS_UPDATE_GOLDEN=1 volvis_tests.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "volvis/io/png.h"
#include "volvis/render/renderer.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

// A pixel channel may differ by up to kChannelTolerance (of 255), which absorbs rounding
// differences between compilers and instruction sets; at most 0.1% of the pixels may differ
// by more, which absorbs a sample landing on the other side of a hard edge.
constexpr int kChannelTolerance = 3;
constexpr double kOutlierFraction = 0.001;

struct GoldenCase {
    const char* name;
    const char* volume;
    Scene scene;
};
// Test listings and failures show the case's name rather than its bytes.
void PrintTo(const GoldenCase& c, std::ostream* out) { *out << c.name; }

Scene base_scene(RenderMode mode) {
    Scene s;
    s.mode = mode;
    s.view.azimuth = 30.f;
    s.view.elevation = 25.f;
    s.image.width = s.image.height = 96;
    return s;
}

// Opacity rising over the Marschner–Lobb signal's upper values, in blue to orange.
TransferFunction1D ml_transfer_function() {
    return TransferFunction1D({{0.f, {0, 0, 0, 0}},
                               {0.45f, {0.1f, 0.3f, 1.f, 0.f}},
                               {0.6f, {0.2f, 0.6f, 1.f, 0.15f}},
                               {0.8f, {1.f, 0.6f, 0.1f, 0.5f}},
                               {1.f, {1.f, 1.f, 1.f, 0.9f}}});
}

std::vector<GoldenCase> golden_cases() {
    std::vector<GoldenCase> cases;
    auto add = [&](const char* name, const char* volume, Scene scene) {
        cases.push_back({name, volume, scene});
    };
    Scene slicer = base_scene(RenderMode::Slicer);
    add("slicer_ml", "builtin:marschner-lobb", slicer);
    Scene slicer_tf = slicer;
    slicer_tf.slicer.use_transfer_function = true;
    slicer_tf.transfer_function = ml_transfer_function();
    add("slicer_tf_ml", "builtin:marschner-lobb", slicer_tf);
    add("mip_shepp_logan", "builtin:shepp-logan:64", base_scene(RenderMode::Mip));

    Scene composite = base_scene(RenderMode::Composite);
    composite.transfer_function = ml_transfer_function();
    for (auto [name, interpolation] :
         {std::pair{"composite_nearest_ml", Interpolation::Nearest},
          std::pair{"composite_linear_ml", Interpolation::Linear},
          std::pair{"composite_cubic_ml", Interpolation::Cubic}}) {
        Scene s = composite;
        s.sampling.interpolation = interpolation;
        add(name, "builtin:marschner-lobb", s);
    }
    // Compositing pre-integrates by default; turned off, each sample is classified
    // alone, as the tri-linear image was before pre-integration became the default.
    Scene plain = composite;
    plain.sampling.preintegration = false;
    add("composite_plain_ml", "builtin:marschner-lobb", plain);
    Scene unshaded = composite;
    unshaded.shading.model = ShadingModel::None;
    add("composite_unshaded_ml", "builtin:marschner-lobb", unshaded);
    Scene gooch = composite;
    gooch.shading.model = ShadingModel::Gooch;
    add("composite_gooch_ml", "builtin:marschner-lobb", gooch);
    Scene enhanced = composite;
    enhanced.shading.boundary.enabled = true;
    enhanced.shading.silhouette.enabled = true;
    add("composite_enhanced_ml", "builtin:marschner-lobb", enhanced);

    Scene iso = base_scene(RenderMode::Isosurface);
    iso.iso.value = 0.5f;
    add("iso_phong_ml", "builtin:marschner-lobb", iso);
    Scene iso_cubic = iso;
    iso_cubic.sampling.interpolation = Interpolation::Cubic;
    iso_cubic.sampling.cubic_gradient = true;
    add("iso_cubic_ml", "builtin:marschner-lobb", iso_cubic);
    Scene iso_sphere = base_scene(RenderMode::Isosurface);
    iso_sphere.iso.value = 20.f;
    iso_sphere.shading.model = ShadingModel::Gooch;
    iso_sphere.view.projection = Projection::Perspective;
    add("iso_gooch_perspective_sphere", "builtin:sphere", iso_sphere);

    Scene tf2d = base_scene(RenderMode::TransferFunction2D);
    TriangleWidget widget;
    widget.base = 0.7f;
    widget.radius = 0.2f;
    widget.color = {1.f, 0.8f, 0.5f};
    widget.opacity = 0.6f;
    tf2d.transfer_function_2d = TransferFunction2D({widget});
    add("tf2d_ml", "builtin:marschner-lobb", tf2d);
    return cases;
}

std::string golden_path(const std::string& name) {
    return std::string(VOLVIS_SOURCE_DIR) + "/tests/golden/" + name + ".png";
}

class GoldenImage : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(GoldenImage, MatchesTheStoredImage) {
    const GoldenCase& c = GetParam();
    FrameCache data(std::make_shared<const Volume>(*make_builtin(c.volume)));
    Image image = data.render(c.scene);
    io::Rgba8Image actual{image.width(), image.height(),
                          image.to_rgba8(c.scene.image.background)};
    std::string path = golden_path(c.name);
    const char* update = std::getenv("VOLVIS_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        io::write_png(path, actual);
        GTEST_SKIP() << "wrote " << path;
    }
    ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing";
    io::Rgba8Image expected = io::read_png(path);
    ASSERT_EQ(expected.width, actual.width);
    ASSERT_EQ(expected.height, actual.height);
    std::size_t outliers = 0;
    int lit = 0;
    for (std::size_t i = 0; i < actual.pixels.size(); ++i) {
        if (std::abs(int(actual.pixels[i]) - int(expected.pixels[i])) > kChannelTolerance)
            ++outliers;
        if (i % 4 != 3 && actual.pixels[i] > 8) ++lit;
    }
    EXPECT_LE(double(outliers), kOutlierFraction * double(actual.pixels.size()))
        << c.name << ": " << outliers << " channels differ by more than "
        << kChannelTolerance;
    EXPECT_GT(lit, 100) << c.name << " is blank";
}

INSTANTIATE_TEST_SUITE_P(Modes, GoldenImage, ::testing::ValuesIn(golden_cases()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace volvis
