#include "volvis/viewer/active_preset.h"

#include <gtest/gtest.h>

#include "volvis/transfer/boundary_transfer_function.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis::viewer {
namespace {

const Rgba kClear{0.f, 0.f, 0.f, 0.f}, kWhite{1.f, 1.f, 1.f, 1.f};

const Volume& head() {
    static const Volume volume = make_ct_like(32);
    return volume;
}

const DataDrivenPresets& head_presets() {
    static const DataDrivenPresets presets = data_driven_presets(head());
    return presets;
}

TEST(ActivePreset, DataDrivenPresetsAreTheVolumesAnalyses) {
    const DataDrivenPresets& p = head_presets();
    EXPECT_EQ(p.defaults.transfer_function,
              default_transfer_functions(head()).transfer_function);
    const BoundaryAnalysis boundaries = analyze_boundaries(head());
    EXPECT_EQ(p.boundaries, boundary_transfer_function(boundaries));
    EXPECT_EQ(p.boundaries_2d, boundary_transfer_function_2d(boundaries));
}

TEST(ActivePreset, NamesThePresetAFunctionIs) {
    const ValueRange range{10.f, 250.f};
    const auto presets = transfer_function_presets(head_presets(), range);
    // "grey" as documented: a ramp from transparent black to opaque white over the range.
    TransferFunction1D ramp({{10.f, kClear}, {250.f, kWhite}});
    EXPECT_EQ(active_preset(ramp, presets), "grey");
    EXPECT_EQ(active_preset(head_presets().defaults.transfer_function, presets),
              "default");
    EXPECT_EQ(active_preset(head_presets().boundaries, presets), "boundaries");

    const auto presets_2d = transfer_function_2d_presets(head_presets());
    ASSERT_EQ(presets_2d.size(), 2u);  // the head has boundaries
    EXPECT_EQ(active_preset(head_presets().defaults.transfer_function_2d, presets_2d),
              "default");
    EXPECT_EQ(active_preset(head_presets().boundaries_2d, presets_2d), "boundaries");
}

TEST(ActivePreset, AnEditedFunctionIsCustom) {
    const auto presets = transfer_function_presets(head_presets(), {10.f, 250.f});
    TransferFunction1D ramp({{0.f, kClear}, {250.f, kWhite}});  // another range's grey
    EXPECT_EQ(active_preset(ramp, presets), kCustomPreset);
    TransferFunction1D added(
        {{10.f, kClear}, {100.f, {1.f, 0.f, 0.f, 0.2f}}, {250.f, kWhite}});
    EXPECT_EQ(active_preset(added, presets), kCustomPreset);
    TransferFunction1D recoloured({{10.f, kClear}, {250.f, {1.f, 1.f, 0.9f, 1.f}}});
    EXPECT_EQ(active_preset(recoloured, presets), kCustomPreset);

    std::vector<TriangleWidget> widgets =
        head_presets().defaults.transfer_function_2d.widgets();
    widgets[0].radius *= 1.5f;  // the widget widened in the editor
    EXPECT_EQ(active_preset(TransferFunction2D(widgets),
                            transfer_function_2d_presets(head_presets())),
              kCustomPreset);
}

TEST(ActivePreset, ScenesOpenWithTheDataDrivenDefaultsWhereTheyLeaveThemUnset) {
    const DataDrivenPresets& p = head_presets();
    Scene opened = with_data_driven_defaults(Scene{}, p);
    EXPECT_EQ(opened.transfer_function, p.defaults.transfer_function);
    EXPECT_EQ(opened.transfer_function_2d, p.defaults.transfer_function_2d);
    EXPECT_EQ(opened.iso.value, p.defaults.isovalue);

    Scene set;
    set.transfer_function = transfer_function_preset("grey", head().range());
    set.iso.value = 7.f;
    Scene kept = with_data_driven_defaults(set, p);
    EXPECT_EQ(kept.transfer_function, set.transfer_function);
    EXPECT_EQ(kept.iso.value, 7.f);
    EXPECT_EQ(kept.transfer_function_2d, p.defaults.transfer_function_2d);
}

}  // namespace
}  // namespace volvis::viewer
