#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "test_support.h"

namespace volvis {
namespace {

TEST(ViewCommand, WithoutADisplayExitsWithOneLineSuggestingRender) {
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    testing::CommandResult r = testing::run_volvis("view builtin:sphere:8");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err,
              "volvis: view: cannot open a window (no display); use `volvis render` to "
              "render to a PNG without a display\n");
}

TEST(ViewCommand, ABadSceneFileFailsBeforeTheWindowOpens) {
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    testing::ScratchDir dir;
    std::string scene = dir.file("scene.json");
    testing::write_file(scene, R"({"sampling": {"step": 0}})");
    testing::CommandResult r =
        testing::run_volvis("view builtin:sphere:8 --scene '" + scene + "'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "volvis: " + scene + ": sampling.step: must be positive\n");
}

TEST(ViewCommand, RefusesToSaveOverWhatItOpensBeforeTheWindowOpens) {
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    testing::ScratchDir dir;
    const std::string scene = dir.file("scene.json"), keep = R"({"mode": "mip"})";
    testing::write_file(scene, keep);
    for (const char* option : {"--save-scene", "--save-render", "--screenshot"}) {
        testing::CommandResult r =
            testing::run_volvis("view builtin:sphere:8 --scene '" + scene + "' " +
                                option + " '" + scene + "'");
        EXPECT_EQ(r.exit_code, 1) << option;
        EXPECT_EQ(r.err, "volvis: " + scene + ": would overwrite the input " + scene +
                             "; nothing was written (choose another output name)\n")
            << option;
        EXPECT_EQ(testing::read_file(scene), keep) << option;
    }
}

}  // namespace
}  // namespace volvis
