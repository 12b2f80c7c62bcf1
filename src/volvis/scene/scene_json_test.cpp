#include "volvis/scene/scene_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "test_support.h"
#include "volvis/util/error.h"

namespace volvis {
namespace {

using nlohmann::json;

// A scene in which every field differs from its default, so that a field the JSON form
// forgot cannot survive the round trip.
Scene full_scene() {
    Scene s;
    s.mode = RenderMode::Isosurface;
    s.view = {Projection::Perspective,
              30.5f,
              -12.f,
              3.f,
              2.5f,
              45.f,
              LookAt{{0.f, -100.f, 50.f}, {50.f, 50.f, 40.f}, {0.f, 0.1f, 1.f}},
              true};
    s.sampling = {Interpolation::Cubic, -0.5f, true, 0.25f, true, true, 0.99f};
    s.slicer.use_transfer_function = true;
    s.mip.use_transfer_function = true;
    s.transfer_function = TransferFunction1D({{0.f, {0.f, 0.f, 0.f, 0.f}},
                                              {95.5f, {0.1f, 0.2f, 0.3f, 0.4f}},
                                              {255.f, {1, 1, 1, 1}}});
    TriangleWidget a{100.f, 20.f, 0.f, 1e30f, {1.f, 0.f, 0.f}, 0.6f};
    TriangleWidget b{200.f, 7.5f, 2.f, 80.f, {0.f, 0.5f, 1.f}, 0.2f};
    s.transfer_function_2d = TransferFunction2D({a, b});
    s.iso = {0.3f, {0.2f, 0.4f, 0.6f}, 0.05f};
    s.shading.model = ShadingModel::Gooch;
    s.shading.phong = {0.2f, 0.6f, 0.3f, 32.f};
    s.shading.gooch = {0.5f, 0.3f, 0.25f, 0.5f};
    s.shading.boundary = {true, 0.1f, 2.f, 0.5f};
    s.shading.silhouette = {true, 0.2f, 3.f, 4.f};
    s.clip = {
        {{{0.f, 0.f, 1.f}, 30.5f}}, CropBox{{1.f, 2.f, 3.f}, {40.f, 50.f, 60.f}}, true};
    s.image = {640, 480, {0.1f, 0.2f, 0.3f, 0.5f}};
    return s;
}

std::string error_of(auto&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

std::string error_of_scene(const std::string& text) {
    return error_of([&] { scene_from_json(json::parse(text)); });
}

TEST(SceneJson, FullSceneRoundTrips) {
    Scene scene = full_scene();
    EXPECT_EQ(scene_from_json(scene_to_json(scene)), scene);
    // Through the text as well: the floats come back exactly.
    EXPECT_EQ(scene_from_json(json::parse(scene_to_json(scene).dump())), scene);
    EXPECT_EQ(scene_from_json(scene_to_json(Scene{})), Scene{});
}

TEST(SceneJson, WritesNamesPointsAndShortDecimals) {
    json j = scene_to_json(full_scene());
    EXPECT_EQ(j["mode"], "iso");
    EXPECT_EQ(j["view"]["projection"], "perspective");
    EXPECT_EQ(j["sampling"]["interpolation"], "cubic");
    EXPECT_EQ(j["shading"]["model"], "gooch");
    EXPECT_EQ(j["transfer_function"][1], json::parse(R"({"value": 95.5,
                                                     "color": [0.1, 0.2, 0.3, 0.4]})"));
    EXPECT_EQ(j["transfer_function_2d"][1],
              json::parse(R"({"base": 200, "radius": 7.5, "gradient_min": 2,
                  "gradient_max": 80, "color": [0, 0.5, 1], "opacity": 0.2})"));
    EXPECT_EQ(j["sampling"]["early_termination"].get<double>(),
              0.99);  // not 0.9900000095
    EXPECT_EQ(j["image"]["width"], 640);
    EXPECT_EQ(j["view"]["mirror"], true);
    json defaults = scene_to_json(Scene{});
    EXPECT_EQ(defaults["view"]["mirror"], false);
    EXPECT_TRUE(defaults["view"]["look_at"].is_null());
    EXPECT_TRUE(defaults["iso"]["value"].is_null());
    EXPECT_EQ(defaults["transfer_function"], json::array());
}

TEST(SceneJson, AbsentKeysKeepTheDefaults) {
    Scene defaults = full_scene();
    Scene scene = scene_from_json(json::parse(R"({"mode": "mip",
        "shading": {"phong": {"ks": 0.5}}, "iso": {"value": null},
        "view": {"look_at": {"eye": [1, 2, 3]}}})"),
                                  defaults);
    Scene expected = defaults;
    expected.mode = RenderMode::Mip;
    expected.shading.phong.ks = 0.5f;
    expected.iso.value.reset();
    expected.view.look_at->eye = {1.f, 2.f, 3.f};  // target and up inherited
    EXPECT_EQ(scene, expected);
    EXPECT_EQ(scene_from_json(json::object(), defaults), defaults);
    // An empty array unsets a transfer function.
    EXPECT_TRUE(scene_from_json(json::parse(R"({"transfer_function": []})"), defaults)
                    .transfer_function.empty());
}

// 1D compositing pre-integrates unless a file turns it off; a file that says nothing of
// it (one written before it was the default, say) composites pre-integrated segments.
TEST(SceneJson, CompositingIsPreintegratedUnlessTurnedOff) {
    EXPECT_TRUE(Scene{}.sampling.preintegration);
    EXPECT_TRUE(
        scene_from_json(json::parse(R"({"mode": "composite", "sampling": {"step": 1}})"))
            .sampling.preintegration);
    const Scene off =
        scene_from_json(json::parse(R"({"sampling": {"preintegration": false}})"));
    EXPECT_FALSE(off.sampling.preintegration);
    EXPECT_FALSE(preintegrates(off));
    EXPECT_EQ(scene_to_json(off)["sampling"]["preintegration"], false);
}

TEST(SceneJson, RangeErrorsNameThePath) {
    EXPECT_EQ(error_of_scene(R"({"shading": {"phong": {"ks": 1.5}}})"),
              "shading.phong.ks: must be within [0, 1]");
    EXPECT_EQ(error_of_scene(R"({"shading": {"phong": {"shininess": -1}}})"),
              "shading.phong.shininess: must be within [0, 10000]");
    EXPECT_EQ(error_of_scene(R"({"shading": {"boundary": {"k_gs": 11}}})"),
              "shading.boundary.k_gs: must be within [0, 10]");
    EXPECT_EQ(error_of_scene(R"({"sampling": {"step": 0}})"),
              "sampling.step: must be positive");
    EXPECT_EQ(error_of_scene(R"({"sampling": {"step": 101}})"),
              "sampling.step: must be within (0, 100]");
    EXPECT_EQ(error_of_scene(R"({"sampling": {"early_termination": 0}})"),
              "sampling.early_termination: must be positive");
    EXPECT_EQ(error_of_scene(R"({"sampling": {"cubic_a": 0.5}})"),
              "sampling.cubic_a: must be within [-1, 0]");
    EXPECT_EQ(error_of_scene(R"({"view": {"zoom": -1}})"), "view.zoom: must be positive");
    EXPECT_EQ(error_of_scene(R"({"view": {"field_of_view": 180}})"),
              "view.field_of_view: must be within (0, 180)");
    EXPECT_EQ(error_of_scene(R"({"view": {"elevation": 91}})"),
              "view.elevation: must be within [-90, 90]");
    EXPECT_EQ(error_of_scene(R"({"iso": {"tolerance": 2}})"),
              "iso.tolerance: must be within (0, 1]");
    EXPECT_EQ(error_of_scene(R"({"image": {"background": [0, 0, 0, 1.5]}})"),
              "image.background[3]: must be within [0, 1]");
}

TEST(SceneJson, NonFiniteNumbersAreRejected) {
    EXPECT_EQ(error_of_scene(R"({"view": {"zoom": 1e39}})"),  // beyond float
              "view.zoom: must be a finite number");
    json j;
    j["view"]["azimuth"] = std::nan("");
    EXPECT_EQ(error_of([&] { scene_from_json(j); }),
              "view.azimuth: must be a finite number");
    j["view"]["azimuth"] = INFINITY;
    EXPECT_EQ(error_of([&] { scene_from_json(j); }),
              "view.azimuth: must be a finite number");
}

TEST(SceneJson, AHundredThousandSquaredImageAndZeroOrNonFiniteStepsAreRefused) {
    EXPECT_EQ(error_of_scene(R"({"image": {"width": 100000, "height": 100000}})"),
              "image.width: must be from 1 to 16384");
    EXPECT_EQ(error_of_scene(R"({"sampling": {"step": 0}})"),
              "sampling.step: must be positive");
    EXPECT_EQ(error_of_scene(R"({"sampling": {"step": -1}})"),
              "sampling.step: must be positive");
    json j;
    for (double step : {double(NAN), double(INFINITY), -double(INFINITY)}) {
        j["sampling"]["step"] = step;
        EXPECT_EQ(error_of([&] { scene_from_json(j); }),
                  "sampling.step: must be a finite number")
            << step;
    }
}

TEST(SceneJson, ImageSizeIsAutomaticOrWithinLimits) {
    EXPECT_EQ(error_of_scene(R"({"image": {"width": 20000, "height": 10}})"),
              "image.width: must be from 1 to 16384");
    EXPECT_EQ(error_of_scene(R"({"image": {"width": 100, "height": -3}})"),
              "image.height: must be from 1 to 16384");
    EXPECT_EQ(
        error_of_scene(R"({"image": {"width": 512}})"),
        "image.height: must be from 1 to 16384 since width is set (0 x 0 is automatic)");
    EXPECT_EQ(error_of_scene(R"({"image": {"width": 1.5}})"),
              "image.width: expected an integer");
    Scene scene =
        scene_from_json(json::parse(R"({"image": {"width": 16384, "height": 1.0}})"));
    EXPECT_EQ(scene.image.width, 16384);
    EXPECT_EQ(scene.image.height, 1);
    EXPECT_EQ(
        scene_from_json(json::parse(R"({"image": {"width": 0, "height": 0}})")).image,
        ImageSettings{});
}

TEST(SceneJson, TypeAndNameErrorsNameThePath) {
    EXPECT_EQ(error_of_scene(R"({"mode": "foo"})"),
              "mode: unknown render mode 'foo' (known: slicer, mip, composite, iso, "
              "tf2d, pathtrace)");
    EXPECT_EQ(error_of_scene(R"({"shading": {"model": "toon"}})"),
              "shading.model: unknown shading model 'toon' (known: none, phong, gooch)");
    EXPECT_EQ(error_of_scene(R"({"mode": 3})"), "mode: expected a string");
    EXPECT_EQ(error_of_scene(R"({"view": {"zoom": "2"}})"),
              "view.zoom: expected a number");
    EXPECT_EQ(error_of_scene(R"({"sampling": {"jitter": 1}})"),
              "sampling.jitter: expected true or false");
    EXPECT_EQ(error_of_scene(R"({"view": {"mirror": "yes"}})"),
              "view.mirror: expected true or false");
    EXPECT_EQ(error_of_scene(R"({"view": []})"), "view: expected an object");
    EXPECT_EQ(error_of_scene(R"([1, 2])"), "expected an object");
    EXPECT_EQ(error_of_scene(R"({"iso": {"color": [1, 1]}})"),
              "iso.color: expected 3 numbers");
    EXPECT_EQ(error_of_scene(R"({"iso": {"value": "x"}})"),
              "iso.value: expected a number");
    EXPECT_EQ(error_of_scene(R"({"transfer_function": 3})"),
              "transfer_function: expected an array");
}

TEST(SceneJson, UnknownKeysAreErrors) {
    EXPECT_EQ(error_of_scene(R"({"colour": 1})"),
              "colour: unknown key (known: mode, view, sampling, slicer, mip, "
              "transfer_function, "
              "transfer_function_2d, iso, shading, clip, pathtrace, image)");
    EXPECT_EQ(error_of_scene(R"({"shading": {"phong": {"kq": 1}}})"),
              "shading.phong.kq: unknown key (known: ka, kd, ks, shininess)");
    EXPECT_EQ(
        error_of_scene(R"({"transfer_function_2d": [{"base": 1, "width": 2}]})"),
        "transfer_function_2d[0].width: unknown key (known: base, radius, gradient_min, "
        "gradient_max, color, opacity)");
}

TEST(SceneJson, LookAtMustBeACamera) {
    EXPECT_EQ(error_of_scene(R"({"view": {"look_at": {"eye": [0, 0, 0]}}})"),
              "view.look_at.target: missing");
    EXPECT_EQ(error_of_scene(
                  R"({"view": {"look_at": {"eye": [1, 1, 1], "target": [1, 1, 1]}}})"),
              "view.look_at.target: must differ from eye");
    EXPECT_EQ(error_of_scene(
                  R"({"view": {"look_at": {"eye": [0, 0, 0], "target": [0, 0, 5]}}})"),
              "view.look_at.up: must be non-zero and not parallel to target - eye");
    Scene scene = scene_from_json(
        json::parse(R"({"view": {"look_at": {"eye": [0, 0, 0], "target": [0, 5, 0]}}})"));
    ASSERT_TRUE(scene.view.look_at);
    EXPECT_EQ(scene.view.look_at->up, (Vec3f{0.f, 0.f, 1.f}));
}

TEST(SceneJson, ClippingMustCutSomething) {
    EXPECT_EQ(
        error_of_scene(R"({"clip": {"planes": [{"normal": [0, 0, 0], "distance": 1}]}})"),
        "clip.planes[0].normal: must not be zero");
    EXPECT_EQ(error_of_scene(R"({"clip": {"planes": [{"normal": [0, 0, 1]}]}})"),
              "clip.planes[0].distance: missing");
    EXPECT_EQ(
        error_of_scene(R"({"clip": {"crop": {"min": [0, 0, 0], "max": [1, 0, 1]}}})"),
        "clip.crop.max: must be above min on every axis");
    json seven = json::parse(R"({"clip": {"planes": []}})");
    for (int i = 0; i < 7; ++i)
        seven["clip"]["planes"].push_back({{"normal", {1, 0, 0}}, {"distance", i}});
    EXPECT_EQ(error_of([&] { scene_from_json(seven); }),
              "clip.planes: at most 6 planes, not 7");
    const Scene cropped = scene_from_json(
        json::parse(R"({"clip": {"crop": {"min": [0, 1, 2], "max": [3, 4, 5]}}})"));
    ASSERT_TRUE(cropped.clip.crop);
    EXPECT_EQ(cropped.clip.crop->max, (Vec3f{3.f, 4.f, 5.f}));
}

const char* kTwoPoints = R"({"value": 0, "color": [0, 0, 0, 0]},
                            {"value": 1, "color": [1, 1, 1, 1]})";

TEST(SceneJson, TransferFunctionErrorsNameThePoint) {
    auto with_points = [](const std::string& more) {
        return error_of_scene(
            str_cat(R"({"transfer_function": [)", kTwoPoints, more, "]}"));
    };
    EXPECT_EQ(with_points(R"(, {"value": 2, "color": [1, 1, 1]})"),
              "transfer_function[2].color: expected 4 numbers");
    EXPECT_EQ(with_points(R"(, {"value": 2, "color": [1, 1, 1, "x"]})"),
              "transfer_function[2].color: expected 4 numbers");
    EXPECT_EQ(with_points(R"(, {"value": 2, "color": [1, 1, -1, 1]})"),
              "transfer_function[2].color[2]: must be within [0, 1]");
    EXPECT_EQ(with_points(R"(, {"value": 0, "color": [1, 1, 1, 1]})"),
              "transfer_function[2].value: repeats the value of transfer_function[0]");
    EXPECT_EQ(with_points(R"(, {"color": [1, 1, 1, 1]})"),
              "transfer_function[2].value: missing");
    EXPECT_EQ(with_points(R"(, 7)"), "transfer_function[2]: expected an object");
    EXPECT_EQ(
        error_of_scene(R"({"transfer_function": [{"value": 0, "color": [0, 0, 0, 0]}]})"),
        "transfer_function: needs at least 2 points (or none)");
}

TEST(SceneJson, WidgetErrorsNameTheWidget) {
    EXPECT_EQ(error_of_scene(R"({"transfer_function_2d": [{"base": 1, "radius": 0}]})"),
              "transfer_function_2d[0].radius: must be positive");
    EXPECT_EQ(error_of_scene(R"({"transfer_function_2d": [{"base": 1},
                                 {"base": 2, "gradient_min": 5, "gradient_max": 4}]})"),
              "transfer_function_2d[1].gradient_max: must not be below gradient_min");
    EXPECT_EQ(error_of_scene(R"({"transfer_function_2d": [{"radius": 3}]})"),
              "transfer_function_2d[0].base: missing");
    // Absent widget keys take TriangleWidget's defaults.
    Scene scene =
        scene_from_json(json::parse(R"({"transfer_function_2d": [{"base": 9}]})"));
    TriangleWidget expected;
    expected.base = 9.f;
    EXPECT_EQ(scene.transfer_function_2d.widgets(),
              std::vector<TriangleWidget>{expected});
}

TEST(TransferFunctionJson, AcceptsAnObjectWithPointsAndPrefixesThePath) {
    json j = json::parse(str_cat(R"({"points": [)", kTwoPoints, "]}"));
    TransferFunction1D tf = transfer_function_from_json(j, "tf");
    EXPECT_EQ(tf.points(),
              (std::vector<ControlPoint>{{0.f, {0, 0, 0, 0}}, {1.f, {1, 1, 1, 1}}}));
    j["points"][1]["color"] = {1, 1};
    EXPECT_EQ(error_of([&] { transfer_function_from_json(j, "tf"); }),
              "tf.points[1].color: expected 4 numbers");
    j["points"][1]["color"] = {1, 1, 1, 1};
    j["name"] = "x";
    EXPECT_EQ(error_of([&] { transfer_function_from_json(j, ""); }),
              "name: unknown key (known: points)");
    EXPECT_EQ(transfer_function_to_json(tf), j.parse(str_cat("[", kTwoPoints, "]")));
}

TEST(TransferFunctionJson, TwoDimensionalAcceptsAnObjectWithWidgets) {
    json j = json::parse(R"({"widgets": [{"base": 4, "opacity": 0.5}]})");
    TriangleWidget expected;
    expected.base = 4.f;
    expected.opacity = 0.5f;
    EXPECT_EQ(transfer_function_2d_from_json(j, "w").widgets(),
              std::vector<TriangleWidget>{expected});
    j["widgets"][0]["radius"] = -2;
    EXPECT_EQ(error_of([&] { transfer_function_2d_from_json(j, "w"); }),
              "w.widgets[0].radius: must be positive");
    EXPECT_TRUE(transfer_function_from_json(json::object(), "").empty());
}

TEST(SceneFile, ReadsPartialFilesWithComments) {
    testing::ScratchDir dir;
    std::string path = dir.file("scene.json");
    testing::write_file(path,
                        "// a comment\n{\"mode\": \"slicer\", /* more */ \"view\": "
                        "{\"zoom\": 3}}\n");
    Scene scene = read_scene_file(path);
    EXPECT_EQ(scene.mode, RenderMode::Slicer);
    EXPECT_EQ(scene.view.zoom, 3.f);
    EXPECT_EQ(scene.sampling, SamplingSettings{});
}

TEST(SceneFile, ErrorsAreOneLineWithTheFileName) {
    testing::ScratchDir dir;
    std::string path = dir.file("scene.json");
    testing::write_file(path, "{\"view\": {\"zoom\": 0}}");
    EXPECT_EQ(error_of([&] { read_scene_file(path); }),
              path + ": view.zoom: must be positive");

    testing::write_file(path, "{\n  \"mode\": \"mip\",\n}\n");
    std::string syntax = error_of([&] { read_scene_file(path); });
    EXPECT_TRUE(syntax.starts_with(path + ": parse error at line 3, column 1:"))
        << syntax;
    EXPECT_EQ(syntax.find('\n'), std::string::npos) << syntax;
    EXPECT_EQ(syntax.find("json.exception"), std::string::npos) << syntax;

    // A number too large for a double is nlohmann's out_of_range, not a parse_error.
    testing::write_file(path, "{\"view\": {\"zoom\": 1e999}}");
    EXPECT_EQ(error_of([&] { read_scene_file(path); }),
              path + ": number overflow parsing '1e999'");
    EXPECT_EQ(error_of([&] { read_transfer_function_file(path); }),
              path + ": number overflow parsing '1e999'");

    std::string missing = dir.file("missing.json");
    EXPECT_EQ(error_of([&] { read_scene_file(missing); }),
              missing + ": cannot open: No such file or directory");
}

TEST(SceneFile, WritesAtomicallyAndReadsBack) {
    testing::ScratchDir dir;
    std::string path = dir.file("scene.json");
    testing::write_file(path, "old contents");
    write_scene_file(full_scene(), path);
    EXPECT_EQ(read_scene_file(path), full_scene());
    EXPECT_EQ(json::parse(testing::read_file(path)), scene_to_json(full_scene()));
    // Only the target is left: the temporary was renamed onto it.
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
        names.push_back(entry.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"scene.json"});
    EXPECT_THROW(write_scene_file(full_scene(), dir.file("no/such/folder/scene.json")),
                 Error);
}

TEST(TransferFunctionFile, ReadsBothFormsAndRejectsAnEmptyFunction) {
    testing::ScratchDir dir;
    std::string path = dir.file("tf.json");
    TransferFunction1D tf = full_scene().transfer_function;
    write_transfer_function_file(tf, path);
    EXPECT_EQ(read_transfer_function_file(path), tf);
    testing::write_file(path, str_cat(R"({"points": [)", kTwoPoints, "]}"));
    EXPECT_EQ(read_transfer_function_file(path).points().size(), 2u);
    testing::write_file(path, "[]");
    EXPECT_EQ(error_of([&] { read_transfer_function_file(path); }),
              path + ": no control points");
    testing::write_file(path, R"([{"value": 0, "color": [0, 0, 0]}])");
    EXPECT_EQ(error_of([&] { read_transfer_function_file(path); }),
              path + ": [0].color: expected 4 numbers");
}

}  // namespace
}  // namespace volvis
