#include "volvis/scene/scene_parameters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "test_support.h"
#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"

namespace volvis {
namespace {

using nlohmann::json;

std::string error_of(auto&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

json::json_pointer pointer_of(std::string_view path) {
    std::string pointer = str_cat("/", path);
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    return json::json_pointer(pointer);
}

// The paths of the values that are not objects: {"a": {"b": 1}} has "a.b".
void leaf_paths(const json& j, const std::string& path, std::set<std::string>& paths) {
    if (!j.is_object()) {
        paths.insert(path);
        return;
    }
    for (const auto& [key, value] : j.items())
        leaf_paths(value, path.empty() ? key : str_cat(path, ".", key), paths);
}

std::set<std::string> leaf_paths(const json& j) {
    std::set<std::string> paths;
    leaf_paths(j, "", paths);
    return paths;
}

template <typename Root>
std::set<std::string> table_paths(std::span<const Parameter<Root>> table) {
    std::set<std::string> paths;
    for (const Parameter<Root>& p : table) paths.emplace(p.path);
    return paths;
}

// A valid value other than the default, set through the entry's accessor.
template <typename Root>
void set_another_value(const Parameter<Root>& p, Root& root) {
    p.visit(root, [&]<typename T>(T& v) {
        if constexpr (std::is_same_v<T, float>) {
            for (double candidate : {double(v) + 0.5, double(v) - 0.5, 0.5 * v})
                if (p.bounds.contains(candidate) && float(candidate) != v) {
                    v = float(candidate);
                    return;
                }
            FAIL() << p.path << ": no other value";
        } else if constexpr (std::is_same_v<T, std::optional<float>>) {
            v = 0.25f;
        } else if constexpr (std::is_same_v<T, int>) {
            v = 7;
        } else if constexpr (std::is_same_v<T, bool>) {
            v = !v;
        } else if constexpr (std::is_enum_v<T>) {
            v = T((int(v) + 1) % int(known_names<T>().size()));
        } else if constexpr (std::is_same_v<T, Rgb>) {
            v = {0.1f, 0.2f, 0.3f};
        } else if constexpr (std::is_same_v<T, Rgba>) {
            v = {0.1f, 0.2f, 0.3f, 0.4f};
        } else if constexpr (std::is_same_v<T, std::optional<LookAt>>) {
            v = LookAt{{0.f, -100.f, 50.f}, {50.f, 50.f, 40.f}, {0.f, 0.1f, 1.f}};
        } else if constexpr (std::is_same_v<T, std::vector<ClipPlane>>) {
            v = {{{0.f, 1.f, 0.f}, 10.f}, {{1.f, -1.f, 0.5f}, -2.f}};
        } else if constexpr (std::is_same_v<T, std::optional<CropBox>>) {
            v = CropBox{{1.f, 2.f, 3.f}, {10.f, 20.f, 30.f}};
        } else if constexpr (std::is_same_v<T, TransferFunction1D>) {
            v = TransferFunction1D({{0.f, {0, 0, 0, 0}}, {1.f, {1, 1, 1, 1}}});
        } else {
            TriangleWidget widget;
            widget.base = 3.f;
            v = TransferFunction2D({widget});
        }
    });
}

Scene every_value_changed() {
    Scene scene;
    for (const SceneParameter& p : scene_parameters()) set_another_value(p, scene);
    // Width and height are both automatic or both set.
    scene.image.height = scene.image.width;
    return scene;
}

TEST(SceneParameters, EveryKeyOfASceneFileIsInTheTableOnce) {
    std::set<std::string> paths = table_paths(scene_parameters());
    EXPECT_EQ(paths.size(), scene_parameters().size());
    EXPECT_EQ(leaf_paths(scene_to_json(Scene{})), paths);

    TriangleWidget widget;
    json widgets = transfer_function_to_json(TransferFunction2D({widget}));
    EXPECT_EQ(leaf_paths(widgets[0]), table_paths(widget_parameters()));
}

TEST(SceneParameters, EachAccessorReachesTheFieldItsPathNames) {
    json defaults = scene_to_json(Scene{});
    for (const SceneParameter& p : scene_parameters()) {
        Scene scene;
        set_another_value(p, scene);
        json changed = scene_to_json(scene);
        for (const std::string& path : leaf_paths(defaults))
            EXPECT_EQ(changed[pointer_of(path)] != defaults[pointer_of(path)],
                      path == p.path)
                << "changing " << p.path << " through its accessor, at " << path;
    }
    for (const WidgetParameter& p : widget_parameters()) {
        TriangleWidget widget;
        set_another_value(p, widget);
        json changed = transfer_function_to_json(TransferFunction2D({widget}))[0];
        json unchanged =
            transfer_function_to_json(TransferFunction2D({TriangleWidget{}}))[0];
        for (const auto& [key, value] : unchanged.items())
            EXPECT_EQ(changed[key] != value, key == p.path) << p.path << " at " << key;
    }
}

// The defaults are read from a default-constructed Scene; what the help and the viewer
// show as the default must be the value Scene{} writes.
TEST(SceneParameters, EveryDefaultIsSceneDefaultsValueAndValid) {
    json defaults = scene_to_json(Scene{});
    for (const SceneParameter& p : scene_parameters()) {
        std::string text = default_text(p);
        std::string value = text.substr(0, text.find(" ("));
        const json& written = defaults[pointer_of(p.path)];
        if (written.is_string()) {
            EXPECT_EQ(value, written.get<std::string>()) << p.path;
        } else if (!written.is_array() || written.empty() || written[0].is_number()) {
            EXPECT_EQ(json::parse(value), written) << p.path;
        }
        if (p.holds<float>()) {
            EXPECT_TRUE(p.bounds.contains(p.default_value<float>())) << p.path;
        }
    }
    EXPECT_EQ(default_text(scene_parameter("sampling.early_termination")), "0.95");
    EXPECT_EQ(default_text(scene_parameter("mode")), "composite");
    EXPECT_EQ(default_text(scene_parameter("iso.value")),
              "null (the middle of the value range)");
    EXPECT_EQ(default_text(scene_parameter("iso.color")), "[0.9, 0.85, 0.75]");
    EXPECT_EQ(scene_from_json(defaults), Scene{});
}

template <typename Root>
void expect_sliders_within_bounds(std::span<const Parameter<Root>> table) {
    for (const Parameter<Root>& p : table) {
        if (p.slider.min == p.slider.max) continue;  // a range from the data
        EXPECT_LT(p.slider.min, p.slider.max) << p.path;
        EXPECT_TRUE(p.bounds.contains(p.slider.min)) << p.path;
        EXPECT_TRUE(p.bounds.contains(p.slider.max)) << p.path;
        if (p.template holds<float>()) {
            float v = p.template default_value<float>();
            EXPECT_TRUE(v >= p.slider.min && v <= p.slider.max) << p.path;
        }
    }
}

TEST(SceneParameters, SlidersLieWithinTheValidRangeAndShowTheDefault) {
    expect_sliders_within_bounds(scene_parameters());
    expect_sliders_within_bounds(widget_parameters());
}

TEST(SceneParameters, BoundsDescribeThemselves) {
    EXPECT_EQ((Bounds{0, 1, true}).to_string(), "(0, 1]");
    EXPECT_EQ((Bounds{-90, 90}).to_string(), "[-90, 90]");
    EXPECT_EQ((Bounds{0, 180, true, true}).to_string(), "(0, 180)");
    EXPECT_EQ((Bounds{0, Bounds::kInf, true}).to_string(), "> 0");
    EXPECT_EQ(Bounds{}.to_string(), "any");
    EXPECT_EQ((Bounds{0, Bounds::kInf, true}).problem(-1), "must be positive");
    EXPECT_EQ((Bounds{0, Bounds::kInf}).problem(-1), "must not be negative");
    EXPECT_EQ((Bounds{2, Bounds::kInf}).problem(1), "must be at least 2");
    EXPECT_EQ((Bounds{0, 100, true}).problem(0), "must be positive");
    EXPECT_EQ((Bounds{0, 100, true}).problem(101), "must be within (0, 100]");
}

// A JSON document with `value` at the entry's place: a scene, or a scene with one widget.
json with_value(const SceneParameter& p, const json& value) {
    json j = json::object();
    j[pointer_of(p.path)] = value;
    return j;
}
json with_value(const WidgetParameter& p, const json& value) {
    json widget = {{"base", 1}};
    widget[std::string(p.path)] = value;
    return {{"transfer_function_2d", {widget}}};
}
std::string json_path(const SceneParameter& p) { return std::string(p.path); }
std::string json_path(const WidgetParameter& p) {
    return str_cat("transfer_function_2d[0].", p.path);
}
float read_back(const SceneParameter& p, const Scene& scene) {
    if (p.holds<std::optional<float>>()) return *p.get<std::optional<float>>(scene);
    return p.get<float>(scene);
}
float read_back(const WidgetParameter& p, const Scene& scene) {
    return p.get<float>(scene.transfer_function_2d.widgets().at(0));
}

template <typename Root>
void expect_ends_accepted_and_outside_refused(std::span<const Parameter<Root>> table) {
    for (const Parameter<Root>& p : table) {
        if (!p.template holds<float>() && !p.template holds<std::optional<float>>())
            continue;
        auto accepts = [&](float v) {
            Scene scene;
            std::string error =
                error_of([&] { scene = scene_from_json(with_value(p, v)); });
            EXPECT_EQ(error, "(no error)") << p.path << " = " << v;
            if (error == "(no error)") {
                EXPECT_EQ(read_back(p, scene), v) << p.path;
            }
        };
        auto refuses = [&](float v) {
            EXPECT_EQ(error_of([&] { scene_from_json(with_value(p, v)); }),
                      str_cat(json_path(p), ": ", p.bounds.problem(v)))
                << p.path << " = " << v;
        };
        const Bounds& b = p.bounds;
        for (auto [end, outwards] :
             {std::pair{b.lo, -Bounds::kInf}, {b.hi, Bounds::kInf}}) {
            bool open = end == b.lo ? b.lo_open : b.hi_open;
            if (std::isinf(end)) {
                accepts(outwards < 0 ? -1e30f : 1e30f);  // unbounded but finite
                continue;
            }
            float at = float(end), outside = std::nextafter(at, float(outwards)),
                  inside = std::nextafter(at, -float(outwards));
            if (open) {
                refuses(at);
                accepts(inside);
            } else {
                accepts(at);
            }
            refuses(outside);
        }
        EXPECT_EQ(error_of([&] { scene_from_json(with_value(p, "1")); }),
                  json_path(p) + ": expected a number");
    }
}

TEST(SceneParameters, JsonAcceptsTheEndsOfEachRangeAndRefusesJustOutside) {
    expect_ends_accepted_and_outside_refused(scene_parameters());
    expect_ends_accepted_and_outside_refused(widget_parameters());
}

TEST(SceneParameters, JsonImageSizeEndsFromTheTable) {
    for (const char* key : {"width", "height"}) {
        const SceneParameter& p = scene_parameter(str_cat("image.", key));
        int lo = int(p.bounds.lo), hi = int(p.bounds.hi);
        for (int size : {lo, hi}) {
            Scene scene =
                scene_from_json({{"image", {{"width", size}, {"height", size}}}});
            EXPECT_EQ(p.get<int>(scene), size);
        }
        const char* other = std::string_view(key) == "width" ? "height" : "width";
        for (int size : {lo - 1, hi + 1}) {
            std::string error = error_of([&] {
                scene_from_json({{"image", {{key, size}, {other, 5}}}});
            });
            EXPECT_TRUE(error.starts_with(
                str_cat("image.", key, ": must be from ", lo, " to ", hi)))
                << error;
        }
    }
}

TEST(SceneParameters, ASceneWrittenAndReadBackIsTheSame) {
    Scene scene = every_value_changed();
    ASSERT_NE(scene, Scene{});
    testing::ScratchDir dir;
    std::string path = dir.file("scene.json");
    write_scene_file(scene, path);
    EXPECT_EQ(read_scene_file(path), scene);
    write_scene_file(Scene{}, path);
    EXPECT_EQ(read_scene_file(path, scene), Scene{});
}

// The file format, key for key, as the code before the table wrote it: files written
// before must read the same, and --dump-scene writes the same bytes.
const char* const kDefaultSceneFile = R"({
  "clip": {
    "crop": null,
    "flat_faces": false,
    "planes": []
  },
  "image": {
    "background": [
      0.0,
      0.0,
      0.0,
      1.0
    ],
    "height": 0,
    "width": 0
  },
  "iso": {
    "color": [
      0.9,
      0.85,
      0.75
    ],
    "tolerance": 0.01,
    "value": null
  },
  "mip": {
    "use_transfer_function": false
  },
  "mode": "composite",
  "pathtrace": {
    "anisotropy": 0.0,
    "environment_intensity": 0.5,
    "light_intensity": 8.0,
    "samples": 32,
    "seed": 0
  },
  "sampling": {
    "cubic_a": -0.75,
    "cubic_gradient": false,
    "early_termination": 0.95,
    "interpolation": "linear",
    "jitter": false,
    "preintegration": true,
    "step": 1.0
  },
  "shading": {
    "ambient_occlusion": {
      "radius": 4.0,
      "strength": 0.0
    },
    "boundary": {
      "enabled": false,
      "k_gc": 0.0,
      "k_ge": 1.0,
      "k_gs": 1.0
    },
    "gooch": {
      "alpha": 0.2,
      "b": 0.4,
      "beta": 0.6,
      "y": 0.4
    },
    "light": {
      "azimuth": -30.0,
      "distance": 0.0,
      "elevation": 30.0
    },
    "model": "phong",
    "phong": {
      "ka": 0.1,
      "kd": 0.7,
      "ks": 0.2,
      "shininess": 100.0
    },
    "shadows": {
      "enabled": false,
      "strength": 1.0
    },
    "silhouette": {
      "enabled": false,
      "k_sc": 0.0,
      "k_se": 1.0,
      "k_ss": 1.0
    }
  },
  "slicer": {
    "use_transfer_function": false
  },
  "transfer_function": [],
  "transfer_function_2d": [],
  "view": {
    "azimuth": 0.0,
    "elevation": 0.0,
    "field_of_view": 30.0,
    "look_at": null,
    "projection": "orthographic",
    "roll": 0.0,
    "zoom": 1.0
  }
})";

TEST(SceneParameters, DefaultSceneFileIsUnchanged) {
    // The one key added since, view.mirror, is false unless set: the file as before.
    json written = scene_to_json(Scene{});
    EXPECT_EQ(written["view"]["mirror"], false);
    written["view"].erase("mirror");
    EXPECT_EQ(written.dump(2), kDefaultSceneFile);
    EXPECT_EQ(scene_from_json(json::parse(kDefaultSceneFile)), Scene{});
}

}  // namespace
}  // namespace volvis
