// The one table of a scene's parameters. For each field of a Scene (and of a 2D transfer
// function's TriangleWidget) it holds the key path that JSON files use, the `volvis render`
// flag if there is one, the values it accepts, a line of help, how the viewer's slider shows
// it, and where the field lives. The rest takes these from here:
//   - scene_json.cpp reads, checks and writes scene files by walking the table;
//   - `volvis render` makes its scene flags and their --help from it, and lists the whole
//     table at the end of its --help (scene_parameter_listing());
//   - the viewer's sliders take their ranges, formats and defaults from it.
//
// Defaults are not in the table: a parameter's default is what a default-constructed Scene
// (or TriangleWidget) holds, from the member initialisers in scene.h. The structs are
// aggregates that code and tests build with {...} everywhere, so those initialisers stay
// either way; reading the defaults from them keeps one copy, where defaults in the table
// would be a second copy that could drift from the first.
#pragma once

#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "volvis/scene/scene.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"
#include "volvis/util/color.h"

namespace volvis {

// A range of numbers, each end open or closed; an infinite end is no bound. A scene's
// numbers must also be finite, whatever their bounds.
struct Bounds {
    static constexpr double kInf = std::numeric_limits<double>::infinity();
    double lo = -kInf, hi = kInf;
    bool lo_open = false, hi_open = false;

    constexpr bool contains(double v) const {
        return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
    // "[-90, 90]", "(0, 1]", "> 0", ">= 0", or "any" when both ends are infinite.
    std::string to_string() const;
    // Why a finite `v` outside the bounds is refused: "must be within [0, 1]", "must be
    // positive", "must not be negative", "must be at least 2", ...
    std::string problem(double v) const;
};

// How the viewer shows a number: a slider from min to max (inside the valid range, and
// narrower where the valid range is too wide to slide through), linear or logarithmic,
// with a printf format. min == max: the range depends on the data (the iso value's is the
// volume's range) and the viewer supplies it.
struct Slider {
    float min = 0.f, max = 0.f;
    bool logarithmic = false;
    const char* format = "%.3f";
};

// A set of render modes: those that read a parameter. A flag given for a mode that does
// not read it is an error (check_flags_fit_mode() in scene_overrides.h).
class ModeSet {
  public:
    constexpr ModeSet(std::initializer_list<RenderMode> modes) {
        for (RenderMode m : modes) bits_ |= bit(m);
    }
    static constexpr ModeSet every() {
        return {RenderMode::Slicer,
                RenderMode::Mip,
                RenderMode::Composite,
                RenderMode::Isosurface,
                RenderMode::TransferFunction2D,
                RenderMode::PathTrace};
    }
    constexpr bool contains(RenderMode m) const { return (bits_ & bit(m)) != 0; }

  private:
    static constexpr unsigned bit(RenderMode m) { return 1u << unsigned(m); }
    unsigned bits_ = 0;
};

// Where a parameter lives: a function from the root struct to the field.
template <typename Root, typename T>
using FieldOf = T& (*)(Root&);
template <typename Root>
using Field = std::variant<
    FieldOf<Root, float>, FieldOf<Root, std::optional<float>>, FieldOf<Root, int>,
    FieldOf<Root, bool>, FieldOf<Root, RenderMode>, FieldOf<Root, Interpolation>,
    FieldOf<Root, Projection>, FieldOf<Root, ShadingModel>, FieldOf<Root, Rgb>,
    FieldOf<Root, Rgba>, FieldOf<Root, std::optional<LookAt>>,
    FieldOf<Root, std::vector<ClipPlane>>, FieldOf<Root, std::optional<CropBox>>,
    FieldOf<Root, TransferFunction1D>, FieldOf<Root, TransferFunction2D>>;

template <typename Root>
struct Parameter {
    std::string_view path{};  // JSON keys from the root joined by '.': "sampling.step"
    std::string_view flag{};  // the `volvis render` flag, "" for none: "--step"
    std::string_view help{};  // one line
    Field<Root> field{};
    Bounds bounds{};  // float, optional float and int fields only
    Slider slider{};  // float fields the viewer shows as sliders only
    // What the default means where its value does not say it ("" otherwise): the unset
    // iso value is the middle of the volume's range.
    std::string_view default_note{};
    ModeSet modes = ModeSet::every();  // the modes that read it

    template <typename T>
    bool holds() const {
        return std::holds_alternative<FieldOf<Root, T>>(field);
    }
    // The field in `root`; throws std::bad_variant_access for the wrong T.
    template <typename T>
    T& get(Root& root) const {
        return std::get<FieldOf<Root, T>>(field)(root);
    }
    template <typename T>
    const T& get(const Root& root) const {
        // The accessor only names the field; nothing is written through it here.
        return std::get<FieldOf<Root, T>>(field)(const_cast<Root&>(root));
    }
    // Calls f with the field in `root`, as T& (or const T&) for the field's type T.
    template <typename F>
    void visit(Root& root, F&& f) const {
        std::visit([&](auto field) { f(field(root)); }, field);
    }
    template <typename F>
    void visit(const Root& root, F&& f) const {
        std::visit([&](auto field) { f(std::as_const(field(const_cast<Root&>(root)))); },
                   field);
    }
    // The value in a default-constructed Root (see the top of this file).
    template <typename T>
    T default_value() const {
        return get<T>(Root{});
    }
    // The last key of the path: "step".
    std::string_view key() const { return path.substr(path.rfind('.') + 1); }
};

using SceneParameter = Parameter<Scene>;
using WidgetParameter = Parameter<TriangleWidget>;  // paths from one widget: "radius"

// Every field of a Scene, in the order scene files list them. Groups ("view.",
// "shading.phong.") hold the fields of one struct.
std::span<const SceneParameter> scene_parameters();
// Every field of a TriangleWidget, an element of "transfer_function_2d".
std::span<const WidgetParameter> widget_parameters();
// The entry of this path; throws Error for a path the table lacks (a programming error).
const SceneParameter& scene_parameter(std::string_view path);
const WidgetParameter& widget_parameter(std::string_view path);

// What a parameter accepts, for help texts: "(0, 1]", "any", "1 to 16384", "true or
// false", "slicer, mip, composite, iso or tf2d", "3 numbers in [0, 1]", ...
std::string accepted_values(const SceneParameter& parameter);
std::string accepted_values(const WidgetParameter& parameter);
// The default in the form a scene file writes it ("0.95", "composite", "false", "null",
// "[0.9, 0.85, 0.75]"), or the default note where there is one.
std::string default_text(const SceneParameter& parameter);
std::string default_text(const WidgetParameter& parameter);
// Every key of a scene file with what it accepts, its default and its help, one line each
// (widget keys as "transfer_function_2d[].radius"); the end of `volvis render --help`.
std::string scene_parameter_listing();

}  // namespace volvis
