#include "volvis/scene/scene_overrides.h"

#include <gtest/gtest.h>

#include "volvis/scene/scene_json.h"
#include "volvis/transfer/boundary_transfer_function.h"
#include "volvis/util/error.h"
#include "volvis/volume/ct_phantom.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

std::string message_of(void (*f)(nlohmann::json&)) {
    nlohmann::json patch;
    try {
        f(patch);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(SceneOverrides, FlagsNameTheirParameters) {
    ASSERT_NE(scene_parameter_of_flag("--step"), nullptr);
    EXPECT_EQ(scene_parameter_of_flag("--step")->path, "sampling.step");
    EXPECT_EQ(scene_parameter_of_flag("--iso-color")->path, "iso.color");
    EXPECT_EQ(scene_parameter_of_flag("--size"), nullptr);  // two parameters
    EXPECT_EQ(scene_parameter_of_flag("--no-such-flag"), nullptr);
}

TEST(SceneOverrides, EachGivenFlagIsOneEntry) {
    nlohmann::json patch = nlohmann::json::object();
    add_scene_override(patch, *scene_parameter_of_flag("--mode"), {{}, {}, "mip", {}});
    add_scene_override(patch, *scene_parameter_of_flag("--azimuth"), {30.f, {}, {}, {}});
    add_scene_override(patch, *scene_parameter_of_flag("--iso-color"),
                       {{}, {}, "1,0.5,0", {}});
    add_scene_override(patch, *scene_parameter_of_flag("--boundary"), {{}, true, {}, {}});
    add_scene_override(patch, *scene_parameter_of_flag("--jitter"), {{}, false, {}, {}});
    add_scene_override(patch, *scene_parameter_of_flag("--roll"), {});  // not given
    add_size_override(patch, "320x240");
    EXPECT_EQ(patch["mode"], "mip");
    EXPECT_EQ(patch["view"]["azimuth"], 30.f);
    EXPECT_FALSE(patch["view"].contains("roll"));
    EXPECT_EQ(patch["iso"]["color"], nlohmann::json({1.f, 0.5f, 0.f}));
    EXPECT_EQ(patch["shading"]["boundary"]["enabled"], true);
    EXPECT_EQ(patch["sampling"]["jitter"], false);
    EXPECT_EQ(patch["image"]["width"], 320);
    EXPECT_EQ(patch["image"]["height"], 240);
    Scene scene = scene_from_json(patch);
    EXPECT_EQ(scene.mode, RenderMode::Mip);
    EXPECT_EQ(scene.image.height, 240);
    nlohmann::json square;
    add_size_override(square, "96");
    EXPECT_EQ(square["image"]["height"], 96);
}

TEST(SceneOverrides, MalformedTextNamesTheFlagAndTheWholeValue) {
    EXPECT_EQ(message_of([](nlohmann::json& p) { add_size_override(p, "12x"); }),
              "--size: '12x' is not 2 numbers separated by 'x'");
    EXPECT_EQ(message_of([](nlohmann::json& p) { add_size_override(p, "12.5"); }),
              "--size: '12.5' is not whole pixels");
    EXPECT_EQ(message_of([](nlohmann::json& p) {
                  add_scene_override(p, *scene_parameter_of_flag("--iso-color"),
                                     {{}, {}, "1,0", {}});
              }),
              "--iso-color: expected 3 numbers, got 2");
}

TEST(SceneOverrides, TransferFunctionPresetsLieOverTheRange) {
    Volume volume = *make_builtin("builtin:sphere:8");
    TransferFunction1D grey = resolve_transfer_function("grey", volume.range());
    EXPECT_EQ(grey, transfer_function_preset("grey", volume.range()));
    EXPECT_THROW(resolve_transfer_function("no-such-file.json", volume.range()), Error);
}

TEST(SceneOverrides, AutoTransferFunctionIsTheBoundariesOfTheVolume) {
    Volume volume = make_ct_like(32);
    EXPECT_EQ(resolve_transfer_function("auto", volume),
              boundary_transfer_function(analyze_boundaries(volume)));
    // Presets and files resolve as by the range alone.
    EXPECT_EQ(resolve_transfer_function("grey", volume),
              resolve_transfer_function("grey", volume.range()));
    // Without the voxels (out-of-core and distributed rendering) it is an error.
    try {
        resolve_transfer_function("auto", volume.range());
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--tf auto"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace volvis
