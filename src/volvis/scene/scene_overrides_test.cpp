#include "volvis/scene/scene_overrides.h"

#include <gtest/gtest.h>

#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

TEST(SceneOverrides, NothingGivenIsAnEmptyPatch) {
    EXPECT_EQ(scene_overrides({}), nlohmann::json::object());
}

TEST(SceneOverrides, EachGivenFlagIsOneEntry) {
    SceneOverrides o;
    o.mode = "mip";
    o.size = "320x240";
    o.azimuth = 30.f;
    o.iso_color = "1,0.5,0";
    o.boundary = true;
    nlohmann::json patch = scene_overrides(o);
    EXPECT_EQ(patch["mode"], "mip");
    EXPECT_EQ(patch["image"]["width"], 320);
    EXPECT_EQ(patch["image"]["height"], 240);
    EXPECT_EQ(patch["view"]["azimuth"], 30.f);
    EXPECT_EQ(patch["iso"]["color"], nlohmann::json({1.f, 0.5f, 0.f}));
    EXPECT_EQ(patch["shading"]["boundary"]["enabled"], true);
    EXPECT_FALSE(patch.contains("sampling"));
    Scene scene = scene_from_json(patch);
    EXPECT_EQ(scene.mode, RenderMode::Mip);
    EXPECT_EQ(scene.image.width, 320);
}

TEST(SceneOverrides, MalformedValuesNameTheFlagAndTheWholeValue) {
    SceneOverrides o;
    o.size = "12x";
    try {
        scene_overrides(o);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--size: '12x' is not 2 numbers separated by 'x'");
    }
    o.size = "12.5";
    EXPECT_THROW(scene_overrides(o), Error);
    o.size.reset();
    o.iso_color = "1,0";
    try {
        scene_overrides(o);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--iso-color: expected 3 numbers, got 2");
    }
}

TEST(SceneOverrides, TransferFunctionPresetsLieOverTheRange) {
    Volume volume = *make_builtin("builtin:sphere:8");
    TransferFunction1D grey = resolve_transfer_function("grey", volume);
    EXPECT_EQ(grey, transfer_function_preset("grey", volume.range()));
    EXPECT_THROW(resolve_transfer_function("no-such-file.json", volume), Error);
}

}  // namespace
}  // namespace volvis
