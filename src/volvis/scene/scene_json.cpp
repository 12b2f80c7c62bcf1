#include "volvis/scene/scene_json.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <vector>

#include "volvis/scene/scene_parameters.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/printable.h"

namespace volvis {

namespace {

using nlohmann::json;

// ---- Paths and errors -----------------------------------------------------------------

std::string member_path(std::string_view path, std::string_view key) {
    return path.empty() ? std::string(key) : str_cat(path, ".", key);
}

std::string element_path(std::string_view path, std::size_t index) {
    return str_cat(path, "[", index, "]");
}

[[noreturn]] void fail(std::string_view path, std::string_view problem) {
    if (path.empty()) throw Error(std::string(problem));
    throw Error(path, problem);
}

// ---- Value ranges and declarations ----------------------------------------------------
// The scene's own ranges are in the table of scene_parameters.cpp; these are for the parts
// of colours, points and cameras.
constexpr Bounds kFinite{};
constexpr Bounds kUnit{0, 1};

// The readers and writers of composite values, declared here for the templates below that
// call them (which find functions of this unnamed namespace only if declared before).
void read_value(const json& j, const std::string& path, std::optional<LookAt>& look_at);
void read_value(const json& j, const std::string& path, std::optional<CropBox>& crop);
template <typename T>
void read_value(const json& j, const std::string& path, std::vector<T>& elements);
void read_value(const json& j, const std::string& path, TriangleWidget& widget);
json to_json_value(const TriangleWidget& widget);

// ---- Reading leaf values --------------------------------------------------------------

float read_float(const json& j, const std::string& path, const Bounds& bounds) {
    if (!j.is_number()) fail(path, "expected a number");
    float v = float(j.get<double>());
    if (!std::isfinite(v)) fail(path, "must be a finite number");
    if (!bounds.contains(v)) fail(path, bounds.problem(v));
    return v;
}

void read_value(const json& j, const std::string& path, float& v, const Bounds& bounds) {
    v = read_float(j, path, bounds);
}

void read_value(const json& j, const std::string& path, std::optional<float>& v,
                const Bounds& bounds) {
    if (j.is_null())
        v.reset();
    else
        v = read_float(j, path, bounds);
}

void read_value(const json& j, const std::string& path, int& v) {
    auto is_int = [](double d) {
        return d == std::floor(d) && std::abs(d) <= std::numeric_limits<int>::max();
    };
    if (!j.is_number() || !is_int(j.get<double>())) fail(path, "expected an integer");
    v = int(j.get<double>());
}

void read_value(const json& j, const std::string& path, bool& v) {
    if (!j.is_boolean()) fail(path, "expected true or false");
    v = j.get<bool>();
}

template <std::size_t N>
std::array<float, N> read_floats(const json& j, const std::string& path,
                                 const Bounds& bounds) {
    auto is_number = [](const json& e) { return e.is_number(); };
    if (!j.is_array() || j.size() != N || !std::all_of(j.begin(), j.end(), is_number))
        fail(path, str_cat("expected ", N, " numbers"));
    std::array<float, N> values;
    for (std::size_t i = 0; i < N; ++i)
        values[i] = read_float(j[i], element_path(path, i), bounds);
    return values;
}

void read_value(const json& j, const std::string& path, Rgb& c) {
    auto [r, g, b] = read_floats<3>(j, path, kUnit);
    c = {r, g, b};
}

void read_value(const json& j, const std::string& path, Rgba& c) {
    auto [r, g, b, a] = read_floats<4>(j, path, kUnit);
    c = {r, g, b, a};
}

void read_value(const json& j, const std::string& path, Vec3f& v) {
    auto [x, y, z] = read_floats<3>(j, path, kFinite);
    v = {x, y, z};
}

template <typename Parse>
auto read_name(const json& j, const std::string& path, Parse parse) {
    if (!j.is_string()) fail(path, "expected a string");
    try {
        return parse(j.get_ref<const std::string&>());
    } catch (const Error& e) {
        fail(path, e.what());
    }
}

void read_value(const json& j, const std::string& path, RenderMode& v) {
    v = read_name(j, path, parse_render_mode);
}
void read_value(const json& j, const std::string& path, Interpolation& v) {
    v = read_name(j, path, parse_interpolation);
}
void read_value(const json& j, const std::string& path, Projection& v) {
    v = read_name(j, path, parse_projection);
}
void read_value(const json& j, const std::string& path, ShadingModel& v) {
    v = read_name(j, path, parse_shading_model);
}

void read_value(const json& j, const std::string& path, TransferFunction1D& tf) {
    tf = transfer_function_from_json(j, path);
}
void read_value(const json& j, const std::string& path, TransferFunction2D& tf) {
    tf = transfer_function_2d_from_json(j, path);
}

// ---- Objects --------------------------------------------------------------------------
// Reads the keys of one JSON object into fields, each through read_value with the key's
// path; finish() then rejects the keys no field asked for.
class ObjectReader {
  public:
    ObjectReader(const json& j, std::string path) : json_(j), path_(std::move(path)) {
        if (!j.is_object()) fail(path_, "expected an object");
    }

    // Defined at the end of this file, where every read_value overload is declared.
    template <typename T, typename... Extra>
    void operator()(std::string_view key, T& field, const Extra&... extra);

    // Marks `key` as known; its value, or null if the object lacks it.
    const json* take(std::string_view key) {
        known_.push_back(key);
        auto it = json_.find(std::string(key));
        return it == json_.end() ? nullptr : &*it;
    }
    bool knows(std::string_view key) const {
        return std::find(known_.begin(), known_.end(), key) != known_.end();
    }

    bool has(std::string_view key) const { return json_.contains(std::string(key)); }
    const std::string& path() const { return path_; }

    void require(std::string_view key) const {
        if (!has(key)) fail(member_path(path_, key), "missing");
    }

    void finish() const {
        for (const auto& [key, value] : json_.items()) {
            if (knows(key)) continue;
            std::string known;
            for (std::string_view k : known_)
                known += str_cat(known.empty() ? "" : ", ", k);
            fail(member_path(path_, key), str_cat("unknown key (known: ", known, ")"));
        }
    }

  private:
    const json& json_;
    std::string path_;
    std::vector<std::string_view> known_;
};

// ---- Writing leaf values --------------------------------------------------------------
// The shortest decimal that reads back as the same float, so that 0.95f is written as
// 0.95 rather than 0.949999988079071.
double to_json_value(float v) {
    std::array<char, 32> text;
    auto written = std::to_chars(text.data(), text.data() + text.size(), v);
    double shortest = v;
    std::from_chars(text.data(), written.ptr, shortest);
    return shortest;
}

int to_json_value(int v) { return v; }
bool to_json_value(bool v) { return v; }
json to_json_value(const Rgb& c) {
    return {to_json_value(c.r), to_json_value(c.g), to_json_value(c.b)};
}
json to_json_value(const Rgba& c) {
    return {to_json_value(c.r), to_json_value(c.g), to_json_value(c.b),
            to_json_value(c.a)};
}
json to_json_value(const Vec3f& v) {
    return {to_json_value(v.x), to_json_value(v.y), to_json_value(v.z)};
}
std::string to_json_value(RenderMode v) { return std::string(to_string(v)); }
std::string to_json_value(Interpolation v) { return std::string(to_string(v)); }
std::string to_json_value(Projection v) { return std::string(to_string(v)); }
std::string to_json_value(ShadingModel v) { return std::string(to_string(v)); }

// Collects fields into a JSON object; the counterpart of ObjectReader for the same
// visit_fields description (of the structs that are not in the table of parameters).
class ObjectWriter {
  public:
    // Defined at the end of this file, where every to_json_value overload is declared.
    template <typename T, typename... Extra>
    void operator()(std::string_view key, const T& field, const Extra&...);
    json take() { return std::move(json_); }

  private:
    json json_ = json::object();
};

// ---- Field lists ----------------------------------------------------------------------
// The scene and its triangle widgets are read and written through the table of parameters
// (scene_parameters.h); the camera and the 1D transfer function's points, which are not
// parameters, through one list per struct that serves both reading and writing.

template <typename V>
void visit_fields(LookAt& s, V& v) {
    v("eye", s.eye);
    v("target", s.target);
    v("up", s.up);
}

template <typename V>
void visit_fields(ControlPoint& s, V& v) {
    v("value", s.value, kFinite);
    v("color", s.color);
}

template <typename V>
void visit_fields(ClipPlane& s, V& v) {
    v("normal", s.normal);
    v("distance", s.distance, kFinite);
}

template <typename V>
void visit_fields(CropBox& s, V& v) {
    v("min", s.min);
    v("max", s.max);
}

template <typename S>
concept HasFields = requires(S& s, ObjectReader& r) {
    visit_fields(s, r);
};

// ---- Rules across fields --------------------------------------------------------------

void check_fields(const ControlPoint&, const ObjectReader& r) {
    r.require("value");
    r.require("color");
}

// The rules of one object read through a table; `prefix` names the object ("image.").
void check_fields(const TriangleWidget& w, std::string_view, const ObjectReader& r) {
    r.require("base");
    if (w.gradient_max < w.gradient_min)
        fail(member_path(r.path(), "gradient_max"), "must not be below gradient_min");
}

void check_fields(const Scene& scene, std::string_view prefix, const ObjectReader& r) {
    if (prefix == "clip." && scene.clip.planes.size() > ClipSettings::kMaxPlanes)
        fail(member_path(r.path(), "planes"),
             str_cat("at most ", ClipSettings::kMaxPlanes, " planes, not ",
                     scene.clip.planes.size()));
    if (prefix == "pathtrace.")
        for (std::string_view key : {"samples", "seed"}) {
            const SceneParameter& p = scene_parameter(str_cat(prefix, key));
            const int v = p.get<int>(scene);
            if (!p.bounds.contains(v))
                fail(member_path(r.path(), key), str_cat("must be ", accepted_values(p)));
        }
    if (prefix != "image.") return;
    const ImageSettings& image = scene.image;
    if (image.width == 0 && image.height == 0) return;  // automatic size
    auto check = [&](std::string_view key, int size, std::string_view other) {
        const Bounds& bounds = scene_parameter(str_cat(prefix, key)).bounds;
        std::string problem = str_cat("must be from ", bounds.lo, " to ", bounds.hi);
        if (size == 0)
            problem += str_cat(" since ", other, " is set (0 x 0 is automatic)");
        if (!bounds.contains(size)) fail(member_path(r.path(), key), problem);
    };
    check("width", image.width, "height");
    check("height", image.height, "width");
}

void check_fields(const ClipPlane& plane, const ObjectReader& r) {
    r.require("normal");
    r.require("distance");
    if (plane.normal == Vec3f{})
        fail(member_path(r.path(), "normal"), "must not be zero");
}

void check_fields(const CropBox& box, const ObjectReader& r) {
    r.require("min");
    r.require("max");
    if (!(box.min.x < box.max.x && box.min.y < box.max.y && box.min.z < box.max.z))
        fail(member_path(r.path(), "max"), "must be above min on every axis");
}

void check_look_at(const LookAt& look_at, const std::string& path) {
    Vec3f direction = look_at.target - look_at.eye;
    if (direction == Vec3f{}) fail(member_path(path, "target"), "must differ from eye");
    // Relative test, so that the scale of the world's units does not matter.
    float sine =
        length(cross(direction, look_at.up)) / (length(direction) * length(look_at.up));
    if (!(sine > 1e-6f))
        fail(member_path(path, "up"),
             "must be non-zero and not parallel to target - eye");
}

// ---- Reading through a table of parameters --------------------------------------------

template <typename Root>
void read_parameter(const json& j, const std::string& path, const Parameter<Root>& p,
                    Root& root) {
    p.visit(root, [&]<typename T>(T& field) {
        if constexpr (std::is_same_v<T, float> || std::is_same_v<T, std::optional<float>>)
            read_value(j, path, field, p.bounds);
        else
            read_value(j, path, field);
    });
}

// Reads the object `j` found at `path` into the entries of `table` whose paths continue
// `prefix` ("" for the root, "view." for its member "view"): an entry one key further is a
// field of this object, an entry more keys further is in a member object, read the same
// way when that key is first met. Keys are read, and listed as known, in table order.
template <typename Root>
void read_parameters(const json& j, const std::string& path, std::string_view prefix,
                     Root& root, std::span<const Parameter<Root>> table) {
    ObjectReader reader(j, path);
    for (const Parameter<Root>& p : table) {
        if (!p.path.starts_with(prefix)) continue;
        std::string_view rest = p.path.substr(prefix.size());
        std::size_t dot = rest.find('.');
        std::string_view key = rest.substr(0, dot);
        if (dot == std::string_view::npos) {
            if (const json* value = reader.take(key))
                read_parameter(*value, member_path(path, key), p, root);
        } else if (!reader.knows(key)) {
            if (const json* value = reader.take(key))
                read_parameters(*value, member_path(path, key),
                                p.path.substr(0, prefix.size() + dot + 1), root, table);
        }
    }
    reader.finish();
    check_fields(root, prefix, reader);
}

// ---- Reading composite values ---------------------------------------------------------

template <HasFields S>
void read_value(const json& j, const std::string& path, S& s) {
    ObjectReader reader(j, path);
    visit_fields(s, reader);
    reader.finish();
    check_fields(s, reader);
}

void read_value(const json& j, const std::string& path, TriangleWidget& widget) {
    read_parameters(j, path, "", widget, widget_parameters());
}

void read_value(const json& j, const std::string& path, std::optional<LookAt>& look_at) {
    if (j.is_null()) {
        look_at.reset();
        return;
    }
    LookAt value = look_at.value_or(LookAt{});
    ObjectReader reader(j, path);
    visit_fields(value, reader);
    reader.finish();
    if (!look_at) {  // nothing to inherit: a camera needs both
        reader.require("eye");
        reader.require("target");
    }
    check_look_at(value, path);
    look_at = value;
}

void read_value(const json& j, const std::string& path, std::optional<CropBox>& crop) {
    if (j.is_null()) {
        crop.reset();
        return;
    }
    CropBox box;
    read_value(j, path, box);
    crop = box;
}

template <typename T>
void read_value(const json& j, const std::string& path, std::vector<T>& elements) {
    if (!j.is_array()) fail(path, "expected an array");
    elements.assign(j.size(), T{});
    for (std::size_t i = 0; i < j.size(); ++i)
        read_value(j[i], element_path(path, i), elements[i]);
}

// Both transfer-function forms: [...] or {"points": [...]} (or "widgets" in 2D). Returns
// the path of the array, for messages about its elements.
template <typename T>
std::string read_list(const json& j, const std::string& path, std::string_view key,
                      std::vector<T>& elements) {
    if (!j.is_object()) {
        read_value(j, path, elements);
        return path;
    }
    ObjectReader reader(j, path);
    reader(key, elements);
    reader.finish();
    return member_path(path, key);
}

void check_distinct_values(const std::vector<ControlPoint>& points,
                           const std::string& path) {
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return points[a].value < points[b].value;
    });
    for (std::size_t i = 1; i < order.size(); ++i) {
        std::size_t first = order[i - 1], second = order[i];
        if (points[first].value == points[second].value)
            fail(member_path(element_path(path, std::max(first, second)), "value"),
                 str_cat("repeats the value of ",
                         element_path(path, std::min(first, second))));
    }
}

// ---- Writing composite values ---------------------------------------------------------

template <HasFields S>
json to_json_value(const S& s) {
    S copy = s;  // visit_fields takes a mutable struct; the writer only reads it
    ObjectWriter writer;
    visit_fields(copy, writer);
    return writer.take();
}

template <typename T>
json to_json_value(const std::optional<T>& v) {
    return v ? json(to_json_value(*v)) : json(nullptr);
}

template <typename T>
json to_json_value(const std::vector<T>& elements) {
    json array = json::array();
    for (const T& e : elements) array.push_back(to_json_value(e));
    return array;
}

json to_json_value(const TransferFunction1D& tf) { return to_json_value(tf.points()); }
json to_json_value(const TransferFunction2D& tf) { return to_json_value(tf.widgets()); }

// ---- Writing through a table of parameters --------------------------------------------

template <typename Root>
json parameters_to_json(const Root& root, std::span<const Parameter<Root>> table) {
    json object = json::object();
    for (const Parameter<Root>& p : table) {
        std::string pointer = str_cat("/", p.path);
        std::replace(pointer.begin(), pointer.end(), '.', '/');
        p.visit(root, [&](const auto& field) {
            object[json::json_pointer(pointer)] = to_json_value(field);
        });
    }
    return object;
}

json to_json_value(const TriangleWidget& widget) {
    return parameters_to_json(widget, widget_parameters());
}

// ---- Field access, once every overload is declared ------------------------------------

template <typename T, typename... Extra>
void ObjectReader::operator()(std::string_view key, T& field, const Extra&... extra) {
    known_.push_back(key);
    auto it = json_.find(std::string(key));
    if (it != json_.end()) read_value(*it, member_path(path_, key), field, extra...);
}

template <typename T, typename... Extra>
void ObjectWriter::operator()(std::string_view key, const T& field, const Extra&...) {
    json_[std::string(key)] = to_json_value(field);
}

// ---- Files ----------------------------------------------------------------------------
// nlohmann's messages start "[json.exception.parse_error.101] "; keep what follows, on
// one line.
std::string parse_problem(const json::exception& e) {
    std::string message = e.what();
    std::size_t end = message.find("] ");
    if (message.starts_with("[json.exception") && end != std::string::npos)
        message.erase(0, end + 2);
    std::replace_if(
        message.begin(), message.end(), [](char c) { return c == '\n' || c == '\r'; },
        ' ');
    return message;
}

json read_json_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, str_cat("cannot open: ", std::strerror(errno)));
    std::string text{std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>()};
    if (in.bad()) throw Error(path, "cannot read");
    try {
        return json::parse(text, nullptr, /*allow_exceptions=*/true,
                           /*ignore_comments=*/true);
    } catch (const json::exception& e) {  // a syntax error, or a number out of range
        throw Error(path, parse_problem(e));
    }
}

// Runs `read` on the file's JSON, prefixing its errors with the file name. Whatever else
// is thrown (a folder read as a file, memory running out) becomes such an Error too, and
// bytes that are not printable (in a key, say) are escaped, so that it is one line.
template <typename Read>
auto read_file_as(const std::string& path, Read read) {
    try {
        json j = read_json_file(path);
        try {
            return read(j);
        } catch (const Error& e) {
            throw Error(path, e.what());
        }
    } catch (const Error& e) {
        throw Error(printable(e.what()));
    } catch (const json::exception& e) {
        throw Error(printable(path), printable(parse_problem(e)));
    } catch (const std::bad_alloc&) {
        throw Error(printable(path), "out of memory");
    } catch (const std::exception& e) {
        throw Error(printable(path), printable(e.what()));
    }
}

void write_json_file(const json& j, const std::string& path) {
    AtomicFile file(path);
    file.stream() << j.dump(2) << '\n';
    file.commit();
}

}  // namespace

// ---- Public API -----------------------------------------------------------------------

nlohmann::json scene_to_json(const Scene& scene) {
    return parameters_to_json(scene, scene_parameters());
}

Scene scene_from_json(const nlohmann::json& json, const Scene& defaults) {
    Scene scene = defaults;
    read_parameters(json, "", "", scene, scene_parameters());
    return scene;
}

Scene read_scene_file(const std::string& path, const Scene& defaults) {
    return read_file_as(path,
                        [&](const json& j) { return scene_from_json(j, defaults); });
}

void write_scene_file(const Scene& scene, const std::string& path) {
    write_json_file(scene_to_json(scene), path);
}

nlohmann::json transfer_function_to_json(const TransferFunction1D& tf) {
    return to_json_value(tf);
}

nlohmann::json transfer_function_to_json(const TransferFunction2D& tf) {
    return to_json_value(tf);
}

TransferFunction1D transfer_function_from_json(const nlohmann::json& json,
                                               std::string_view json_path) {
    std::vector<ControlPoint> points;
    std::string path = read_list(json, std::string(json_path), "points", points);
    if (points.empty()) return {};
    if (points.size() < 2) fail(path, "needs at least 2 points (or none)");
    check_distinct_values(points, path);
    return TransferFunction1D(std::move(points));
}

TransferFunction2D transfer_function_2d_from_json(const nlohmann::json& json,
                                                  std::string_view json_path) {
    std::vector<TriangleWidget> widgets;
    read_list(json, std::string(json_path), "widgets", widgets);
    return TransferFunction2D(std::move(widgets));
}

TransferFunction1D read_transfer_function_file(const std::string& path) {
    return read_file_as(path, [](const json& j) {
        TransferFunction1D tf = transfer_function_from_json(j, "");
        if (tf.empty()) throw Error("no control points");
        return tf;
    });
}

void write_transfer_function_file(const TransferFunction1D& tf, const std::string& path) {
    write_json_file(transfer_function_to_json(tf), path);
}

}  // namespace volvis
