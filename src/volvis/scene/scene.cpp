#include "volvis/scene/scene.h"

#include <array>
#include <utility>

#include "volvis/util/error.h"
#include "volvis/util/printable.h"

namespace volvis {

namespace {

template <typename Enum, std::size_t N>
using NameTable = std::array<std::pair<Enum, std::string_view>, N>;

constexpr NameTable<RenderMode, 6> kRenderModes{{{RenderMode::Slicer, "slicer"},
                                                 {RenderMode::Mip, "mip"},
                                                 {RenderMode::Composite, "composite"},
                                                 {RenderMode::Isosurface, "iso"},
                                                 {RenderMode::TransferFunction2D, "tf2d"},
                                                 {RenderMode::PathTrace, "pathtrace"}}};
constexpr NameTable<Interpolation, 3> kInterpolations{
    {{Interpolation::Nearest, "nearest"},
     {Interpolation::Linear, "linear"},
     {Interpolation::Cubic, "cubic"}}};
constexpr NameTable<Projection, 2> kProjections{
    {{Projection::Orthographic, "orthographic"},
     {Projection::Perspective, "perspective"}}};
constexpr NameTable<ShadingModel, 3> kShadingModels{{{ShadingModel::None, "none"},
                                                     {ShadingModel::Phong, "phong"},
                                                     {ShadingModel::Gooch, "gooch"}}};

template <typename Enum, std::size_t N>
std::string_view name_of(const NameTable<Enum, N>& table, Enum value) {
    for (const auto& [v, name] : table)
        if (v == value) return name;
    return "unknown";  // only for a value cast from an out-of-range integer
}

// `what` names the kind in the message: "unknown render mode 'foo' (known: slicer, ...)".
template <typename Enum, std::size_t N>
Enum parse_name(const NameTable<Enum, N>& table, std::string_view what,
                std::string_view name) {
    std::string known;
    for (const auto& [value, value_name] : table) {
        if (value_name == name) return value;
        known += str_cat(known.empty() ? "" : ", ", value_name);
    }
    throw Error(
        str_cat("unknown ", what, " '", printable(name), "' (known: ", known, ")"));
}

template <typename Enum, std::size_t N>
std::vector<std::string_view> names_of(const NameTable<Enum, N>& table) {
    std::vector<std::string_view> names;
    for (const auto& [value, name] : table) names.push_back(name);
    return names;
}

}  // namespace

template <>
std::vector<std::string_view> known_names<RenderMode>() {
    return names_of(kRenderModes);
}
template <>
std::vector<std::string_view> known_names<Interpolation>() {
    return names_of(kInterpolations);
}
template <>
std::vector<std::string_view> known_names<Projection>() {
    return names_of(kProjections);
}
template <>
std::vector<std::string_view> known_names<ShadingModel>() {
    return names_of(kShadingModels);
}

std::string_view to_string(RenderMode mode) { return name_of(kRenderModes, mode); }
std::string_view to_string(Interpolation interpolation) {
    return name_of(kInterpolations, interpolation);
}
std::string_view to_string(Projection projection) {
    return name_of(kProjections, projection);
}
std::string_view to_string(ShadingModel model) { return name_of(kShadingModels, model); }

RenderMode parse_render_mode(std::string_view name) {
    return parse_name(kRenderModes, "render mode", name);
}
Interpolation parse_interpolation(std::string_view name) {
    return parse_name(kInterpolations, "interpolation", name);
}
Projection parse_projection(std::string_view name) {
    return parse_name(kProjections, "projection", name);
}
ShadingModel parse_shading_model(std::string_view name) {
    return parse_name(kShadingModels, "shading model", name);
}

}  // namespace volvis
