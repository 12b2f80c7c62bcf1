// End-to-end tests of `volvis view`: they open real windows, so ctest runs this binary
// under xvfb-run (see CMakeLists.txt).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <tuple>

#include "test_support.h"
#include "volvis/io/png.h"

namespace volvis {
namespace {

using testing::CommandResult;
using testing::run_volvis;
using testing::ScratchDir;

constexpr int kSidebarWidth = 430;  // as the viewer lays out its window

int luminance(const io::Rgba8Image& image, int x, int y) {
    const std::uint8_t* p = &image.pixels[(std::size_t(y) * image.width + x) * 4];
    return (p[0] + p[1] + p[2]) / 3;
}

// The share of pixels in columns [x0, x1) brighter than `threshold`.
double bright_share(const io::Rgba8Image& image, int x0, int x1, int threshold) {
    std::size_t bright = 0, total = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = x0; x < x1; ++x, ++total)
            bright += luminance(image, x, y) > threshold;
    return double(bright) / double(total);
}

// The screenshot shows the sidebar (text and widgets: many pixels brighter than its dark
// background, but far from all) and the volume (bright pixels in the view).
void expect_panels_and_volume(const std::string& screenshot) {
    io::Rgba8Image image = io::read_png(screenshot);
    ASSERT_EQ(image.width, 1280);
    ASSERT_EQ(image.height, 800);
    double panel = bright_share(image, 0, kSidebarWidth, 100);
    EXPECT_GT(panel, 0.02) << "no panel text or widgets";
    EXPECT_LT(panel, 0.5);
    EXPECT_GT(bright_share(image, kSidebarWidth, image.width, 60), 0.01)
        << "no volume in the view";
}

void expect_success(const CommandResult& r) {
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
}

TEST(ViewerWindow, ShowsABuiltinVolumeAndThePanels) {
    ScratchDir dir;
    for (const char* panel : {"raycaster", "tf"}) {
        std::string shot = dir.file(std::string(panel) + ".png");
        expect_success(run_volvis("view builtin:marschner-lobb --frames 3 --panel " +
                                  std::string(panel) + " --screenshot " + shot));
        expect_panels_and_volume(shot);
    }
}

TEST(ViewerWindow, ShowsTheCtHeadSliceStack) {
    VOLVIS_REQUIRE_DATASETS();
    ScratchDir dir;
    std::string shot = dir.file("head.png"), scene = dir.file("scene.json");
    testing::write_file(scene, R"({"transfer_function": [
        {"value": -1117, "color": [0, 0, 0, 0]}, {"value": 1200, "color": [1, 1, 1, 0]},
        {"value": 2248, "color": [1, 1, 1, 1]}], "image": {"width": 200, "height": 200}})");
    expect_success(run_volvis("view " + testing::dataset_path("CThead/CThead") +
                              " --slice-stack --raw-dims 256x256 --raw-type int16"
                              " --byte-order big --spacing 1,1,2 --panel load --frames 3"
                              " --scene " +
                              scene + " --screenshot " + shot));
    expect_panels_and_volume(shot);
}

TEST(ViewerWindow, ASavedSceneRendersIdenticallyFromTheCommandLine) {
    ScratchDir dir;
    std::string scene = dir.file("scene.json"), viewed = dir.file("viewed.png"),
                rendered = dir.file("rendered.png");
    expect_success(run_volvis("view builtin:sphere:32 --frames 2 --save-scene " + scene +
                              " --save-render " + viewed));
    expect_success(
        run_volvis("render builtin:sphere:32 --scene " + scene + " -o " + rendered));
    io::Rgba8Image a = io::read_png(viewed), b = io::read_png(rendered);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_TRUE(a.pixels == b.pixels);
}

TEST(ViewerWindow, PathTracingRefinesOverIdleFramesToTheCommandLinesImage) {
    ScratchDir dir;
    std::string scene = dir.file("scene.json"), saved = dir.file("saved.json"),
                viewed = dir.file("viewed.png"), rendered = dir.file("rendered.png");
    testing::write_file(scene, R"({"mode": "pathtrace", "pathtrace": {"samples": 5},
        "image": {"width": 48, "height": 40}})");
    CommandResult r =
        run_volvis("view builtin:sphere:32 --frames 2 --log-frames --scene " + scene +
                   " --save-scene " + saved + " --save-render " + viewed);
    expect_success(r);
    // Each idle frame at full quality adds a sample; the fifth completes the image.
    std::size_t at = 0;
    for (int samples = 1; samples <= 5; ++samples) {
        at = r.out.find("level 3, 48x40, " + std::to_string(samples) + " samples,", at);
        ASSERT_NE(at, std::string::npos) << samples << "\n" << r.out;
    }
    EXPECT_NE(r.out.find("5 samples, rendered in", at), std::string::npos);
    EXPECT_NE(r.out.find("full quality", at), std::string::npos);
    EXPECT_EQ(r.out.find("6 samples"), std::string::npos) << r.out;
    // The sums of five frames of a sample are those of one frame of five.
    expect_success(
        run_volvis("render builtin:sphere:32 --scene " + saved + " -o " + rendered));
    EXPECT_TRUE(io::read_png(viewed).pixels == io::read_png(rendered).pixels);
}

TEST(ViewerWindow, RendersAtTheViewsPixelSizeUnlessTheSceneHasASize) {
    ScratchDir dir;
    std::string scene = dir.file("scene.json"), render = dir.file("render.png");
    // The view is the window less the sidebar; under Xvfb a window unit is a pixel.
    for (auto [window, width, height] :
         {std::tuple{"1280x800", 1280 - kSidebarWidth, 800},
          std::tuple{"900x500", 900 - kSidebarWidth, 500}}) {
        expect_success(run_volvis(std::string("view builtin:sphere:32 --frames 2") +
                                  " --window-size " + window + " --save-scene " + scene +
                                  " --save-render " + render));
        io::Rgba8Image image = io::read_png(render);
        EXPECT_EQ(image.width, width) << window;
        EXPECT_EQ(image.height, height) << window;
        nlohmann::json saved = nlohmann::json::parse(testing::read_file(scene));
        EXPECT_EQ(saved["image"]["width"], width);
        EXPECT_EQ(saved["image"]["height"], height);
    }
    // A scene's own size is kept, and saved again.
    std::string sized = dir.file("sized.json");
    testing::write_file(sized, R"({"image": {"width": 123, "height": 77}})");
    expect_success(run_volvis("view builtin:sphere:32 --frames 2 --scene " + sized +
                              " --save-scene " + scene + " --save-render " + render));
    io::Rgba8Image image = io::read_png(render);
    EXPECT_EQ(image.width, 123);
    EXPECT_EQ(image.height, 77);
    nlohmann::json saved = nlohmann::json::parse(testing::read_file(scene));
    EXPECT_EQ(saved["image"]["width"], 123);
    EXPECT_EQ(saved["image"]["height"], 77);
}

nlohmann::json saved_scene(const std::string& replay_script) {
    ScratchDir dir;
    std::string script = dir.file("input.txt"), scene = dir.file("scene.json");
    testing::write_file(script, replay_script);
    CommandResult r = run_volvis("view builtin:sphere:32 --replay " + script +
                                 " --save-scene " + scene);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(testing::read_file(scene));
}

TEST(ViewerWindow, ReplayedDragRotatesAndClickAddsAControlPoint) {
    nlohmann::json before = saved_scene("wait 1\n");
    nlohmann::json after = saved_scene(
        "move view 0.5 0.5\npress left\nmove view 0.6 0.5\nmove view 0.7 0.5\n"
        "release left\n"
        "panel tf\nwait 3\n"
        "move tf 0.25 0.2\npress left\nrelease left\nwait 2\n");
    // A horizontal drag turns the camera about the up axis (z): the eye leaves the
    // y axis through the centre, height unchanged.
    std::vector<float> eye0 = before["view"]["look_at"]["eye"];
    std::vector<float> eye1 = after["view"]["look_at"]["eye"];
    EXPECT_GT(std::abs(eye1[0] - eye0[0]), 1.f);
    EXPECT_NEAR(eye1[2], eye0[2], 1e-3f);
    // One point more, a quarter into the range, at opacity 0.8 (a fifth from the top).
    const nlohmann::json& points0 = before["transfer_function"];
    const nlohmann::json& points1 = after["transfer_function"];
    ASSERT_EQ(points1.size(), points0.size() + 1);
    float lo = points0.front()["value"], hi = points0.back()["value"];
    bool found = false;
    for (const nlohmann::json& p : points1) {
        float value = p["value"], opacity = p["color"][3];
        if (std::abs(value - (lo + 0.25f * (hi - lo))) < 0.02f * (hi - lo) &&
            std::abs(opacity - 0.8f) < 0.03f)
            found = true;
    }
    EXPECT_TRUE(found) << points1.dump();
}

TEST(ViewerWindow, AFailedOpenKeepsTheVolumeAndTheSceneAndShowsTheError) {
    ScratchDir dir;
    std::string bad_volume = dir.file("cut.nrrd"), bad_scene = dir.file("bad.json"),
                script = dir.file("input.txt");
    testing::write_file(bad_volume,
                        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: "
                        "raw\n\n0123");
    testing::write_file(bad_scene, R"({"view": {"zoom": 0}})");
    testing::write_file(script, "wait 2\ndrop " + bad_volume + "\nwait 5\ndrop " +
                                    bad_scene + "\nwait 2\n");
    std::string scene_before = dir.file("before.json"),
                render_before = dir.file("before.png"),
                scene_after = dir.file("after.json"),
                render_after = dir.file("after.png");
    expect_success(run_volvis("view builtin:sphere:32 --frames 2 --save-scene " +
                              scene_before + " --save-render " + render_before));
    CommandResult r =
        run_volvis("view builtin:sphere:32 --log-frames --replay " + script +
                   " --save-scene " + scene_after + " --save-render " + render_after);
    expect_success(r);
    EXPECT_NE(r.out.find("error: " + bad_volume + ": truncated: "), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("error: " + bad_scene + ": view.zoom: must be positive"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(testing::read_file(scene_after), testing::read_file(scene_before));
    EXPECT_TRUE(io::read_png(render_after).pixels == io::read_png(render_before).pixels);
}

// Pixels of the sidebar in the error banner's red.
int red_sidebar_pixels(const io::Rgba8Image& image) {
    int red = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < kSidebarWidth; ++x) {
            const std::uint8_t* p = &image.pixels[(std::size_t(y) * image.width + x) * 4];
            red += p[0] > 140 && p[1] < 60 && p[2] < 60;
        }
    return red;
}

TEST(ViewerWindow, AnErrorStaysInARedBannerUntilDismissed) {
    ScratchDir dir;
    std::string bad_scene = dir.file("bad.json"), good_scene = dir.file("good.json"),
                script = dir.file("input.txt"), shot = dir.file("shot.png");
    testing::write_file(bad_scene, R"({"view": {"zoom": 0}})");
    testing::write_file(good_scene, R"({"view": {"zoom": 1.5}})");
    // The error, then a message that replaces the old "Opened" one but not the error.
    std::string failing =
        "wait 2\ndrop " + bad_scene + "\nwait 2\ndrop " + good_scene + "\nwait 3\n";
    testing::write_file(script, failing);
    CommandResult r = run_volvis("view builtin:sphere:32 --log-frames --replay " +
                                 script + " --screenshot " + shot);
    expect_success(r);
    EXPECT_NE(r.out.find("message: Loaded scene " + good_scene), std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("error dismissed"), std::string::npos) << r.out;
    // A banner across the sidebar: 400 pixels wide, two lines high at the least.
    EXPECT_GT(red_sidebar_pixels(io::read_png(shot)), 400 * 30);

    std::string dismissing =
        failing + "move dismiss 0.5 0.5\npress left\nrelease left\nwait 2\n";
    testing::write_file(script, dismissing);
    std::string dismissed_shot = dir.file("dismissed.png");
    r = run_volvis("view builtin:sphere:32 --log-frames --replay " + script +
                   " --screenshot " + dismissed_shot);
    expect_success(r);
    EXPECT_NE(r.out.find("error dismissed"), std::string::npos) << r.out;
    EXPECT_EQ(red_sidebar_pixels(io::read_png(dismissed_shot)), 0);
}

TEST(ViewerWindow, AReplayNamingAnAbsentRegionFails) {
    ScratchDir dir;
    std::string script = dir.file("input.txt");
    testing::write_file(script, "move nowhere 0.5 0.5\n");
    CommandResult r = run_volvis("view builtin:sphere:16 --replay " + script);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("no region 'nowhere' is on screen"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace volvis
