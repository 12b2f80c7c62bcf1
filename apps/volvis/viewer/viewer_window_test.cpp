// End-to-end tests of `volvis view`: they open real windows, so ctest runs this binary
// under xvfb-run (see CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "test_support.h"
#include "volvis/io/png.h"
#include "volvis/util/error.h"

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
        at = r.out.find(str_cat("level 3, 48x40, ", samples, " samples,"), at);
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

// The scenes the viewer holds after each of `steps` (parts of a replay script) in turn,
// in one run, started on `start_scene` if given.
std::vector<nlohmann::json> scenes_after_each(const std::vector<std::string>& steps,
                                              const std::string& start_scene = "") {
    ScratchDir dir;
    std::string script, script_path = dir.file("input.txt");
    for (std::size_t i = 0; i < steps.size(); ++i)
        script +=
            str_cat(steps[i], "save ", dir.file(str_cat("scene", i, ".json")), "\n");
    testing::write_file(script_path, script);
    std::string command = "view builtin:sphere:32 --replay " + script_path;
    if (!start_scene.empty()) {
        testing::write_file(dir.file("start.json"), start_scene);
        command += " --scene " + dir.file("start.json");
    }
    CommandResult r = run_volvis(command);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<nlohmann::json> scenes;
    for (std::size_t i = 0; i < steps.size(); ++i)
        scenes.push_back(nlohmann::json::parse(
            testing::read_file(dir.file(str_cat("scene", i, ".json")))));
    return scenes;
}

// The scene the viewer holds after `replay_script`, started on `start_scene` if given.
nlohmann::json scene_after(const std::string& replay_script,
                           const std::string& start_scene = "") {
    return scenes_after_each({replay_script}, start_scene)[0];
}

const char* const kDrag =
    "move view 0.5 0.5\npress left\nmove view 0.6 0.55\nmove view 0.7 0.6\n"
    "release left\nwait 2\n";
const char* const kUndo = "move undo 0.5 0.5\npress left\nrelease left\nwait 2\n";
const char* const kRedo = "move redo 0.5 0.5\npress left\nrelease left\nwait 2\n";

TEST(ViewerWindow, UndoTakesBackAWholeDragAndRedoRestoresIt) {
    // The drag's moves are one step: one undo returns to the start.
    const std::vector<nlohmann::json> dragging =
        scenes_after_each({"wait 1\n", kDrag, kUndo, kRedo});
    const nlohmann::json &before = dragging[0], &dragged = dragging[1];
    ASSERT_NE(dragged["view"], before["view"]);
    EXPECT_EQ(dragging[2]["view"], before["view"]);
    EXPECT_EQ(dragging[3]["view"], dragged["view"]);
    // Two edits, two undos: a control point added, then the drag.
    std::string add_point =
        "panel tf\nwait 3\nmove tf 0.25 0.2\npress left\nrelease left\nwait 2\n";
    const std::vector<nlohmann::json> editing =
        scenes_after_each({"wait 1\n", add_point + kDrag, kUndo, kUndo});
    const nlohmann::json &both = editing[1], &one_undone = editing[2];
    EXPECT_EQ(editing[0], before);
    ASSERT_EQ(both["transfer_function"].size(), before["transfer_function"].size() + 1);
    EXPECT_EQ(one_undone["view"], before["view"]);
    EXPECT_EQ(one_undone["transfer_function"], both["transfer_function"]);
    EXPECT_EQ(editing[3], before);
}

TEST(ViewerWindow, CtrlZUndoesAndCtrlShiftZRedoes) {
    const std::vector<nlohmann::json> scenes =
        scenes_after_each({"wait 1\n", kDrag, "key ctrl+z\nwait 2\n",
                           "key ctrl+shift+z\nwait 2\n", "key z\nwait 2\n"});
    const nlohmann::json &before = scenes[0], &dragged = scenes[1];
    ASSERT_NE(dragged["view"], before["view"]);
    EXPECT_EQ(scenes[2]["view"], before["view"]);
    EXPECT_EQ(scenes[3]["view"], dragged["view"]);
    // Without Ctrl, z is no shortcut.
    EXPECT_EQ(scenes[4]["view"], dragged["view"]);
}

// A script's save never replaces a file the run read: the scene it started from, or a
// scene the script dropped on the window; nor do the scene and images it saves at the
// end.
TEST(ViewerWindow, AScriptedSaveSparesTheFilesTheRunRead) {
    ScratchDir dir;
    const std::string start = dir.file("start.json"), dropped = dir.file("dropped.json"),
                      script = dir.file("input.txt");
    const std::string start_text = R"({"view": {"zoom": 1.5}})",
                      dropped_text = R"({"view": {"zoom": 2}})";
    testing::write_file(start, start_text);
    testing::write_file(dropped, dropped_text);
    const std::string drop = "wait 1\ndrop " + dropped + "\nwait 2\n";
    for (const auto& [replay, flags, spared] :
         {std::tuple{"wait 1\nsave " + start + "\n", std::string(), start},
          std::tuple{drop + "save " + dropped + "\n", std::string(), dropped},
          std::tuple{drop, " --save-scene " + dropped, dropped},
          std::tuple{drop, " --save-render " + dropped, dropped},
          std::tuple{drop, " --screenshot " + dropped, dropped}}) {
        testing::write_file(script, replay);
        CommandResult r = run_volvis("view builtin:sphere:32 --scene " + start +
                                     " --replay " + script + flags);
        EXPECT_NE(r.exit_code, 0) << replay << flags;
        EXPECT_NE(r.err.find(spared + ": would overwrite the input " + spared),
                  std::string::npos)
            << r.err;
    }
    EXPECT_EQ(testing::read_file(start), start_text);
    EXPECT_EQ(testing::read_file(dropped), dropped_text);
}

TEST(ViewerWindow, ASceneSavedAndReopenedSavesTheSameBytesAndRendersTheSame) {
    ScratchDir dir;
    std::string script = dir.file("input.txt"), first = dir.file("first.json"),
                second = dir.file("second.json"), viewed = dir.file("viewed.png"),
                rendered = dir.file("rendered.png");
    // A turned, zoomed and cropped view, in perspective.
    testing::write_file(script, std::string(kDrag) + "wheel 2\nwait 2\n");
    testing::write_file(dir.file("start.json"),
                        R"({"view": {"projection": "perspective", "azimuth": 20},
                            "clip": {"crop": {"min": [2, 3, 4], "max": [25, 28, 30]}}})");
    expect_success(run_volvis("view builtin:sphere:32 --scene " + dir.file("start.json") +
                              " --replay " + script + " --save-scene " + first));
    expect_success(run_volvis("view builtin:sphere:32 --frames 3 --scene " + first +
                              " --save-scene " + second + " --save-render " + viewed));
    EXPECT_EQ(testing::read_file(second), testing::read_file(first));
    expect_success(
        run_volvis("render builtin:sphere:32 --scene " + second + " -o " + rendered));
    EXPECT_TRUE(io::read_png(viewed).pixels == io::read_png(rendered).pixels);
}

TEST(ViewerWindow, DraggingACropBoxHandleMovesItsFace) {
    // The default view looks along +y with x to the right: the upper x face's handle is
    // half the box (15.5 of the 53.7 units of the diagonal over the view's 800 pixels)
    // right of the centre of the 850 x 800 view, at 0.5 + 231 / 850.
    const char* start = R"({"clip": {"crop": {"min": [0, 0, 0], "max": [31, 31, 31]}}})";
    const std::vector<nlohmann::json> scenes = scenes_after_each(
        {"wait 1\n",
         "move view 0.772 0.5\npress left\nmove view 0.7 0.5\nmove view 0.6 0.5\n"
         "release left\nwait 2\n"},
        start);
    const nlohmann::json& crop = scenes[1]["clip"]["crop"];
    // 0.172 of 850 pixels at 53.7 / 800 units a pixel: 9.8 units in.
    EXPECT_NEAR(float(crop["max"][0]), 31.f - 9.8f, 0.5f) << crop.dump();
    EXPECT_EQ(crop["max"][1], 31);
    EXPECT_EQ(crop["min"], nlohmann::json::parse("[0, 0, 0]"));
    // The camera did not turn.
    EXPECT_EQ(scenes[1]["view"], scenes[0]["view"]);
}

TEST(ViewerWindow, FourUpShowsTheSlicesAndAClickInOneMovesTheCursor) {
    ScratchDir dir;
    std::string script = dir.file("input.txt"), shot = dir.file("four-up.png");
    // In the axial slice, a quarter from the top, halfway across. Turned as the default
    // camera, which looks along +y with z up, the slice has x right and -y up (what
    // faces the viewer on top).
    testing::write_file(
        script, "wait 2\nmove axial 0.5 0.25\npress left\nrelease left\nwait 3\n");
    CommandResult r =
        run_volvis("view builtin:sphere:32 --four-up --log-frames --replay " + script +
                   " --screenshot " + shot);
    expect_success(r);
    // The axial view is 424 x 399 pixels; the 31-unit box fits its height with 2 %
    // margin: a quarter up is 0.25 * 31 * 1.02 from the centre 15.5, towards -y.
    std::size_t at = r.out.rfind("cursor ");
    ASSERT_NE(at, std::string::npos) << r.out;
    float x = 0.f, y = 0.f, z = 0.f;
    ASSERT_EQ(std::sscanf(r.out.c_str() + at, "cursor %f %f %f", &x, &y, &z), 3);
    EXPECT_NEAR(x, 15.5f, 0.2f);
    EXPECT_NEAR(y, 15.5f - 0.25f * 31.f * 1.02f, 0.3f);
    EXPECT_FLOAT_EQ(z, 15.5f);
    // Every quadrant shows something: the slices' greys and the 3D view.
    io::Rgba8Image image = io::read_png(shot);
    for (auto [x0, y0] : {std::pair{kSidebarWidth, 0}, std::pair{856, 0},
                          std::pair{kSidebarWidth, 401}, std::pair{856, 401}}) {
        int bright = 0;
        for (int yy = y0; yy < y0 + 399; ++yy)
            for (int xx = x0; xx < x0 + 424; ++xx)
                bright += luminance(image, xx, yy) > 40;
        EXPECT_GT(bright, 424 * 399 / 10) << x0 << "," << y0;
    }
}

const char* const kClick = " 0.5 0.5\npress left\nrelease left\nwait 2\n";

TEST(ViewerWindow, TheFirst2dWidgetStartsSelectedAndTypedNumbersEditAPoint) {
    // Remove widget shows only for a selected widget. Then a point added at opacity
    // 0.8, and its opacity slider clicked a quarter along: ImGui's slider takes the
    // value under the mouse, within its grab's width.
    const std::vector<nlohmann::json> scenes = scenes_after_each(
        {"wait 1\n", std::string("panel tf2d\nwait 3\nmove remove_widget") + kClick,
         "panel tf\nwait 3\nmove tf 0.25 0.2\npress left\nrelease left\nwait 2\n"
         "move point_opacity 0.25 0.5\npress left\nrelease left\nwait 2\n"});
    const nlohmann::json &before = scenes[0], &removed = scenes[1], &typed = scenes[2];
    EXPECT_EQ(removed["transfer_function_2d"].size() + 1,
              before["transfer_function_2d"].size());
    ASSERT_EQ(typed["transfer_function"].size(), before["transfer_function"].size() + 1);
    bool found = false;
    for (const nlohmann::json& p : typed["transfer_function"])
        found |= std::abs(float(p["color"][3]) - 0.25f) < 0.04f;
    EXPECT_TRUE(found) << typed["transfer_function"].dump();
}

TEST(ViewerWindow, TheClipPanelAddsACropBoxAndAPlane) {
    nlohmann::json scene = scene_after(std::string("panel clip\nwait 3\nmove crop_box") +
                                       kClick + "move add_plane" + kClick);
    // The whole volume (31 units a side), and a plane x > 15.5.
    EXPECT_EQ(scene["clip"]["crop"]["min"], nlohmann::json::parse("[0, 0, 0]"));
    EXPECT_EQ(scene["clip"]["crop"]["max"], nlohmann::json::parse("[31, 31, 31]"));
    ASSERT_EQ(scene["clip"]["planes"].size(), 1u);
    EXPECT_EQ(scene["clip"]["planes"][0]["normal"], nlohmann::json::parse("[1, 0, 0]"));
    EXPECT_EQ(scene["clip"]["planes"][0]["distance"], 15.5);
}

TEST(ViewerWindow, TheLegendShowsTheTransferFunctionsColoursUpTheRange) {
    ScratchDir dir;
    std::string scene = dir.file("scene.json"), shot = dir.file("shot.png");
    // Red at the lowest value, blue at the highest (builtin:sphere spans 0 to 27.7).
    testing::write_file(scene, R"({"transfer_function": [
        {"value": 0, "color": [1, 0, 0, 0.5]}, {"value": 28, "color": [0, 0, 1, 0.5]}]})");
    expect_success(run_volvis("view builtin:sphere:32 --frames 2 --scene " + scene +
                              " --screenshot " + shot));
    io::Rgba8Image image = io::read_png(shot);
    // The legend: 16 x 260 pixels, 12 from the view's right edge, centred in height; its
    // left 60 % shows the colour.
    auto pixel = [&](int x, int y) {
        const std::uint8_t* p = &image.pixels[(std::size_t(y) * image.width + x) * 4];
        return std::tuple{int(p[0]), int(p[1]), int(p[2])};
    };
    auto [r_top, g_top, b_top] = pixel(1255, 272);
    auto [r_bottom, g_bottom, b_bottom] = pixel(1255, 527);
    EXPECT_GT(b_top, 200);
    EXPECT_LT(r_top, 40);
    EXPECT_GT(r_bottom, 200);
    EXPECT_LT(b_bottom, 40);
    EXPECT_LT(g_top + g_bottom, 40);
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
