#include "volvis/viewer/active_preset.h"

#include <gtest/gtest.h>

#include "volvis/scene/resolve_scene.h"

namespace volvis::viewer {
namespace {

const Rgba kClear{0.f, 0.f, 0.f, 0.f}, kWhite{1.f, 1.f, 1.f, 1.f};

TEST(ActivePreset, NamesThePresetAFunctionIs) {
    // "grey" as documented: a ramp from transparent black to opaque white over the range.
    TransferFunction1D ramp({{10.f, kClear}, {250.f, kWhite}});
    EXPECT_EQ(active_preset(ramp, {10.f, 250.f}), "grey");
    // A scene without a function gets the TU Delft one.
    Scene resolved = resolve_scene(Scene{}, Vec3i(8, 8, 8), Vec3f(1, 1, 1), {0.f, 255.f});
    EXPECT_EQ(active_preset(resolved.transfer_function, {0.f, 255.f}), "tudelft");
}

TEST(ActivePreset, AnEditedFunctionIsCustom) {
    TransferFunction1D ramp({{10.f, kClear}, {250.f, kWhite}});
    EXPECT_EQ(active_preset(ramp, {0.f, 250.f}),
              kCustomPreset);  // another volume's range
    TransferFunction1D added(
        {{10.f, kClear}, {100.f, {1.f, 0.f, 0.f, 0.2f}}, {250.f, kWhite}});
    EXPECT_EQ(active_preset(added, {10.f, 250.f}), kCustomPreset);
    TransferFunction1D recoloured({{10.f, kClear}, {250.f, {1.f, 1.f, 0.9f, 1.f}}});
    EXPECT_EQ(active_preset(recoloured, {10.f, 250.f}), kCustomPreset);
}

}  // namespace
}  // namespace volvis::viewer
