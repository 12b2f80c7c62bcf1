#include "volvis/scene/scene_parameters.h"

#include <array>
#include <charconv>
#include <type_traits>

#include "volvis/util/error.h"

namespace volvis {

std::string Bounds::to_string() const {
    if (lo == -kInf && hi == kInf) return "any";
    if (hi == kInf) return str_cat(lo_open ? "> " : ">= ", lo);
    if (lo == -kInf) return str_cat(hi_open ? "< " : "<= ", hi);
    return str_cat(lo_open ? "(" : "[", lo, ", ", hi, hi_open ? ")" : "]");
}

std::string Bounds::problem(double v) const {
    if (lo == 0 && lo_open && v <= 0) return "must be positive";
    if (hi == kInf) {
        if (lo == 0 && !lo_open) return "must not be negative";
        return str_cat("must be ", lo_open ? "greater than " : "at least ", lo);
    }
    if (lo == -kInf) return str_cat("must be ", hi_open ? "less than " : "at most ", hi);
    return str_cat("must be within ", to_string());
}

namespace {

// The accessor of a field, `expr` naming it from the root `r`: FIELD(Scene, view.zoom).
#define FIELD(Root, expr)    \
    +[](Root & r) -> auto& { \
        return r.expr;       \
    }

constexpr Bounds kUnit{0, 1};
constexpr Bounds kPositive{0, Bounds::kInf, true};
constexpr Bounds kNonNegative{0, Bounds::kInf};
constexpr Bounds kEnhancementFactor{0, 10};
constexpr Bounds kEnhancementExponent{0, 100};
// The modes that sample along the rays (the slicer takes one sample on its plane), that
// composite, and that shade.
constexpr ModeSet kMarching{RenderMode::Mip, RenderMode::Composite,
                            RenderMode::Isosurface, RenderMode::TransferFunction2D};
constexpr ModeSet kCompositing{RenderMode::Composite, RenderMode::TransferFunction2D};
constexpr ModeSet kShaded{RenderMode::Composite, RenderMode::Isosurface,
                          RenderMode::TransferFunction2D};
constexpr ModeSet kIsosurface{RenderMode::Isosurface};
// The modes that light the volume with the key light, and path tracing alone.
constexpr ModeSet kLit{RenderMode::Composite, RenderMode::Isosurface,
                       RenderMode::TransferFunction2D, RenderMode::PathTrace};
constexpr ModeSet kPathTrace{RenderMode::PathTrace};
// The modes that shadows and ambient occlusion light (lighting_volume.h).
constexpr ModeSet kLitByVolume{RenderMode::Composite, RenderMode::Isosurface};
constexpr Slider kUnitSlider{0.f, 1.f};
constexpr Slider kFactorSlider{0.f, 10.f};
constexpr Slider kExponentSlider{0.f, 100.f, true, "%.2f"};

// In the order of the scene file; a struct's fields stay together.
constexpr SceneParameter kSceneParameters[] = {
    {.path = "mode",
     .flag = "--mode",
     .help = "Render mode",
     .field = FIELD(Scene, mode)},

    {.path = "view.projection",
     .flag = "--projection",
     .help = "Camera projection",
     .field = FIELD(Scene, view.projection)},
    {.path = "view.azimuth",
     .flag = "--azimuth",
     .help = "Degrees about the volume's z axis",
     .field = FIELD(Scene, view.azimuth)},
    {.path = "view.elevation",
     .flag = "--elevation",
     .help = "Degrees above the xy plane",
     .field = FIELD(Scene, view.elevation),
     .bounds = {-90, 90}},
    {.path = "view.roll",
     .flag = "--roll",
     .help = "Degrees about the view direction",
     .field = FIELD(Scene, view.roll)},
    {.path = "view.zoom",
     .flag = "--zoom",
     .help = "Magnification (1 fits the volume's diagonal)",
     .field = FIELD(Scene, view.zoom),
     .bounds = {0, 1000, true},
     .slider = {0.01f, 1000.f, true}},  // the viewer's mouse wheel zooms within this
    {.path = "view.field_of_view",
     .flag = "--fov",
     .help = "Vertical field of view in degrees (perspective)",
     .field = FIELD(Scene, view.field_of_view),
     .bounds = {0, 180, true, true},
     .slider = {5.f, 120.f}},
    {.path = "view.look_at",
     .help = "A camera {\"eye\": [x, y, z], \"target\": [x, y, z], \"up\": [x, y, z]} "
             "in world units instead of the orbit; up defaults to +z",
     .field = FIELD(Scene, view.look_at)},
    {.path = "view.mirror",
     .help = "Flip the image left-right (set for a left-handed patient frame)",
     .field = FIELD(Scene, view.mirror)},

    {.path = "sampling.interpolation",
     .flag = "--interp",
     .help = "Reconstruction filter",
     .field = FIELD(Scene, sampling.interpolation)},
    {.path = "sampling.cubic_a",
     .help = "Keys cubic kernel parameter",
     .field = FIELD(Scene, sampling.cubic_a),
     .bounds = {-1, 0},
     .slider = {-1.f, 0.f}},
    {.path = "sampling.cubic_gradient",
     .help = "Tri-cubic gradients instead of central differences (cubic only)",
     .field = FIELD(Scene, sampling.cubic_gradient),
     .modes = kShaded},
    {.path = "sampling.step",
     .flag = "--step",
     .help = "Sample distance in voxels (1: one sample per voxel)",
     .field = FIELD(Scene, sampling.step),
     .bounds = {0, 100, true},
     .slider = {0.1f, 8.f, true, "%.2f"},
     .modes = kMarching},
    {.path = "sampling.jitter",
     .flag = "--jitter",
     .help = "Jitter ray starts per pixel against wood-grain banding",
     .field = FIELD(Scene, sampling.jitter),
     .modes = kMarching},
    {.path = "sampling.preintegration",
     .flag = "--preintegration",
     .help = "Classify the segments between samples (pre-integration), not each "
             "sample alone: smooth thin features at a coarse step",
     .field = FIELD(Scene, sampling.preintegration),
     .modes = {RenderMode::Composite}},
    {.path = "sampling.early_termination",
     .flag = "--early-termination",
     .help = "Stop rays at this opacity",
     .field = FIELD(Scene, sampling.early_termination),
     .bounds = {0, 1, true},
     .slider = {0.05f, 1.f},
     .modes = kCompositing},

    {.path = "slicer.use_transfer_function",
     .help = "The slicer colours by the transfer function, not by grey values",
     .field = FIELD(Scene, slicer.use_transfer_function),
     .modes = {RenderMode::Slicer}},
    {.path = "mip.use_transfer_function",
     .help = "MIP colours by the transfer function, not by a grey ramp",
     .field = FIELD(Scene, mip.use_transfer_function),
     .modes = {RenderMode::Mip}},

    {.path = "transfer_function",
     .help = "1D transfer function, [{\"value\": v, \"color\": [r, g, b, a]}, ...] or "
             "{\"points\": [...]}",
     .field = FIELD(Scene, transfer_function),
     .default_note = "the tudelft preset",
     .modes = {RenderMode::Slicer, RenderMode::Mip, RenderMode::Composite,
               RenderMode::PathTrace}},
    {.path = "transfer_function_2d",
     .help = "2D transfer function, [{\"base\": v, ...}, ...] or {\"widgets\": [...]} "
             "with the keys of transfer_function_2d[] below",
     .field = FIELD(Scene, transfer_function_2d),
     .default_note = "one widget on the upper half of the range",
     .modes = {RenderMode::TransferFunction2D}},

    {.path = "iso.value",
     .flag = "--iso",
     .help = "Iso value",
     .field = FIELD(Scene, iso.value),
     .default_note = "the middle of the value range",
     .modes = kIsosurface},
    {.path = "iso.color",
     .flag = "--iso-color",
     .help = "Iso surface colour r,g,b",
     .field = FIELD(Scene, iso.color),
     .modes = kIsosurface},
    {.path = "iso.tolerance",
     .help = "Bisection stops within this many voxels of the surface",
     .field = FIELD(Scene, iso.tolerance),
     .bounds = {0, 1, true},
     .slider = {0.001f, 1.f, true, "%.3f"},
     .modes = kIsosurface},

    {.path = "shading.model",
     .flag = "--shading",
     .help = "Shading model",
     .field = FIELD(Scene, shading.model),
     .modes = kShaded},
    {.path = "shading.light.azimuth",
     .flag = "--light-azimuth",
     .help = "Degrees the light lies to the right of the view direction (0: headlight)",
     .field = FIELD(Scene, shading.light.azimuth),
     .bounds = {-180, 180},
     .slider = {-180.f, 180.f, false, "%.0f"},
     .modes = kLit},
    {.path = "shading.light.elevation",
     .flag = "--light-elevation",
     .help = "Degrees the light lies above the view direction (0: headlight)",
     .field = FIELD(Scene, shading.light.elevation),
     .bounds = {-90, 90},
     .slider = {-90.f, 90.f, false, "%.0f"},
     .modes = kLit},
    {.path = "shading.light.distance",
     .flag = "--light-distance",
     .help = "0: a directional light; else a point light this many half diagonals of "
             "the volume from its centre, casting the shadows",
     .field = FIELD(Scene, shading.light.distance),
     .bounds = kNonNegative,
     .slider = {0.f, 10.f},
     .modes = kLitByVolume},
    {.path = "shading.phong.ka",
     .help = "Phong ambient coefficient",
     .field = FIELD(Scene, shading.phong.ka),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kShaded},
    {.path = "shading.phong.kd",
     .help = "Phong diffuse coefficient",
     .field = FIELD(Scene, shading.phong.kd),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kShaded},
    {.path = "shading.phong.ks",
     .help = "Phong specular coefficient",
     .field = FIELD(Scene, shading.phong.ks),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kShaded},
    {.path = "shading.phong.shininess",
     .help = "Phong specular exponent",
     .field = FIELD(Scene, shading.phong.shininess),
     .bounds = {0, 10000},
     .slider = {1.f, 1000.f, true, "%.0f"},
     .modes = kShaded},
    {.path = "shading.gooch.b",
     .help = "Gooch blue of the cool colour",
     .field = FIELD(Scene, shading.gooch.b),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kShaded},
    {.path = "shading.gooch.y",
     .help = "Gooch yellow of the warm colour",
     .field = FIELD(Scene, shading.gooch.y),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kShaded},
    {.path = "shading.gooch.alpha",
     .help = "Gooch share of the base colour in the cool colour",
     .field = FIELD(Scene, shading.gooch.alpha),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kShaded},
    {.path = "shading.gooch.beta",
     .help = "Gooch share of the base colour in the warm colour",
     .field = FIELD(Scene, shading.gooch.beta),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kShaded},
    {.path = "shading.boundary.enabled",
     .flag = "--boundary",
     .help = "Boundary enhancement (Rheingans & Ebert), opacity times k_gc + k_gs * "
             "|grad|^k_ge",
     .field = FIELD(Scene, shading.boundary.enabled),
     .modes = kShaded},
    {.path = "shading.boundary.k_gc",
     .help = "Constant factor of the boundary enhancement",
     .field = FIELD(Scene, shading.boundary.k_c),
     .bounds = kEnhancementFactor,
     .slider = kFactorSlider,
     .modes = kShaded},
    {.path = "shading.boundary.k_gs",
     .help = "Factor of the boundary enhancement's gradient term",
     .field = FIELD(Scene, shading.boundary.k_s),
     .bounds = kEnhancementFactor,
     .slider = kFactorSlider,
     .modes = kShaded},
    {.path = "shading.boundary.k_ge",
     .help = "Exponent of the boundary enhancement's gradient",
     .field = FIELD(Scene, shading.boundary.k_e),
     .bounds = kEnhancementExponent,
     .slider = kExponentSlider,
     .modes = kShaded},
    {.path = "shading.silhouette.enabled",
     .flag = "--silhouette",
     .help = "Silhouette enhancement (Rheingans & Ebert), opacity times k_sc + k_ss * "
             "(1 - |n . v|)^k_se",
     .field = FIELD(Scene, shading.silhouette.enabled),
     .modes = kShaded},
    {.path = "shading.silhouette.k_sc",
     .help = "Constant factor of the silhouette enhancement",
     .field = FIELD(Scene, shading.silhouette.k_c),
     .bounds = kEnhancementFactor,
     .slider = kFactorSlider,
     .modes = kShaded},
    {.path = "shading.silhouette.k_ss",
     .help = "Factor of the silhouette enhancement's edge-on term",
     .field = FIELD(Scene, shading.silhouette.k_s),
     .bounds = kEnhancementFactor,
     .slider = kFactorSlider,
     .modes = kShaded},
    {.path = "shading.silhouette.k_se",
     .help = "Exponent of the silhouette enhancement's 1 - |n . v|",
     .field = FIELD(Scene, shading.silhouette.k_e),
     .bounds = kEnhancementExponent,
     .slider = kExponentSlider,
     .modes = kShaded},
    {.path = "shading.shadows.enabled",
     .flag = "--shadows",
     .help = "Volumetric shadows: colours times the transmittance towards the light",
     .field = FIELD(Scene, shading.shadows.enabled),
     .modes = kLitByVolume},
    {.path = "shading.shadows.strength",
     .flag = "--shadow-strength",
     .help = "How much of the shadow shows (0: none, 1: all of it)",
     .field = FIELD(Scene, shading.shadows.strength),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kLitByVolume},
    {.path = "shading.ambient_occlusion.strength",
     .flag = "--ao",
     .help = "Ambient occlusion strength (0: off)",
     .field = FIELD(Scene, shading.ambient_occlusion.strength),
     .bounds = kUnit,
     .slider = kUnitSlider,
     .modes = kLitByVolume},
    {.path = "shading.ambient_occlusion.radius",
     .flag = "--ao-radius",
     .help = "Radius in voxels of the neighbourhood that occludes",
     .field = FIELD(Scene, shading.ambient_occlusion.radius),
     .bounds = {0, 64, true},
     .slider = {1.f, 32.f, false, "%.1f"},
     .modes = kLitByVolume},

    {.path = "clip.planes",
     .flag = "--clip-plane",
     .help =
         "Clipping plane nx,ny,nz,d in world units, cutting away n.x > d (repeatable, "
         "at most 6); in files [{\"normal\": [x, y, z], \"distance\": d}, ...]",
     .field = FIELD(Scene, clip.planes)},
    {.path = "clip.crop",
     .flag = "--crop",
     .help = "Crop box x0,x1,y0,y1,z0,z1 in world units; in files {\"min\": [x, y, z], "
             "\"max\": [x, y, z]}",
     .field = FIELD(Scene, clip.crop)},
    {.path = "clip.flat_faces",
     .flag = "--flat-cut-faces",
     .help = "Shade the faces the cuts expose flat, with the plane's normal, not the "
             "gradient",
     .field = FIELD(Scene, clip.flat_faces),
     .modes = kShaded},

    {.path = "pathtrace.samples",
     .flag = "--samples",
     .help = "Path-traced samples per pixel",
     .field = FIELD(Scene, pathtrace.samples),
     .bounds = {1, 1 << 20},
     .modes = kPathTrace},
    {.path = "pathtrace.seed",
     .flag = "--seed",
     .help = "Seed of the path tracer's random numbers",
     .field = FIELD(Scene, pathtrace.seed),
     .bounds = {0, 2147483647},
     .modes = kPathTrace},
    {.path = "pathtrace.anisotropy",
     .flag = "--anisotropy",
     .help = "Henyey-Greenstein g: > 0 scatters forward, 0 isotropically, < 0 back",
     .field = FIELD(Scene, pathtrace.anisotropy),
     .bounds = {-1, 1, true, true},
     .slider = {-0.99f, 0.99f, false, "%.2f"},
     .modes = kPathTrace},
    {.path = "pathtrace.light_intensity",
     .flag = "--light-intensity",
     .help = "Key light's irradiance (its radiance times its solid angle)",
     .field = FIELD(Scene, pathtrace.light_intensity),
     .bounds = kNonNegative,
     .slider = {0.f, 50.f, false, "%.2f"},
     .modes = kPathTrace},
    {.path = "pathtrace.environment_intensity",
     .flag = "--environment",
     .help = "Radiance of the uniform white environment light",
     .field = FIELD(Scene, pathtrace.environment_intensity),
     .bounds = kNonNegative,
     .slider = {0.f, 4.f, false, "%.2f"},
     .modes = kPathTrace},

    // Width and height are both 0 (automatic) or both within the bounds; --size sets both.
    // The viewer's resolution box keeps them within its slider range.
    {.path = "image.width",
     .help = "Image width in pixels (0 x 0: square, the volume's diagonal in voxels)",
     .field = FIELD(Scene, image.width),
     .bounds = {1, 16384},
     .slider = {16.f, 4096.f},
     .default_note = "automatic"},
    {.path = "image.height",
     .help = "Image height in pixels (0 x 0: square, the volume's diagonal in voxels)",
     .field = FIELD(Scene, image.height),
     .bounds = {1, 16384},
     .slider = {16.f, 4096.f},
     .default_note = "automatic"},
    {.path = "image.background",
     .help = "Background colour r, g, b, a",
     .field = FIELD(Scene, image.background)},
};

constexpr WidgetParameter kWidgetParameters[] = {
    {.path = "base",
     .help = "Data value of the apex (required)",
     .field = FIELD(TriangleWidget, base)},
    {.path = "radius",
     .help = "Half-width in data values at the largest gradient magnitude",
     .field = FIELD(TriangleWidget, radius),
     .bounds = kPositive},
    {.path = "gradient_min",
     .help = "Lowest gradient magnitude covered",
     .field = FIELD(TriangleWidget, gradient_min),
     .bounds = kNonNegative},
    {.path = "gradient_max",
     .help = "Highest gradient magnitude covered (not below gradient_min)",
     .field = FIELD(TriangleWidget, gradient_max),
     .bounds = kNonNegative},
    {.path = "color", .help = "Colour r, g, b", .field = FIELD(TriangleWidget, color)},
    {.path = "opacity",
     .help = "Opacity on the apex line, per reference step",
     .field = FIELD(TriangleWidget, opacity),
     .bounds = kUnit,
     .slider = kUnitSlider},
};

#undef FIELD

template <typename T>
inline constexpr bool kIsName =
    std::is_same_v<T, RenderMode> || std::is_same_v<T, Interpolation> ||
    std::is_same_v<T, Projection> || std::is_same_v<T, ShadingModel>;

// The type of the field a parameter names.
template <typename Root, typename F>
using FieldType = std::remove_reference_t<std::invoke_result_t<F, Root&>>;

// The shortest decimal that reads back as the same float, as scene files write it.
std::string number_text(float v) {
    std::array<char, 32> text;
    auto written = std::to_chars(text.data(), text.data() + text.size(), v);
    return std::string(text.data(), written.ptr);
}

template <typename... Floats>
std::string numbers_text(Floats... v) {
    std::string text;
    ((text += str_cat(text.empty() ? "[" : ", ", number_text(v))), ...);
    return text + "]";
}

template <typename Root>
std::string accepted_values_of(const Parameter<Root>& p) {
    return std::visit(
        [&](auto field) -> std::string {
            using T = FieldType<Root, decltype(field)>;
            if constexpr (std::is_same_v<T, float>) {
                return p.bounds.to_string();
            } else if constexpr (std::is_same_v<T, std::optional<float>>) {
                return str_cat(p.bounds.to_string(), " or null");
            } else if constexpr (std::is_same_v<T, int>) {
                return str_cat(static_cast<long long>(p.bounds.lo), " to ",
                               static_cast<long long>(p.bounds.hi));
            } else if constexpr (std::is_same_v<T, bool>) {
                return "true or false";
            } else if constexpr (kIsName<T>) {
                std::vector<std::string_view> names = known_names<T>();
                std::string text;
                for (std::size_t i = 0; i < names.size(); ++i)
                    text += str_cat(i == 0                  ? ""
                                    : i + 1 == names.size() ? " or "
                                                            : ", ",
                                    names[i]);
                return text;
            } else if constexpr (std::is_same_v<T, Rgb>) {
                return "3 numbers in [0, 1]";
            } else if constexpr (std::is_same_v<T, Rgba>) {
                return "4 numbers in [0, 1]";
            } else if constexpr (std::is_same_v<T, std::optional<LookAt>>) {
                return "null or a camera";
            } else if constexpr (std::is_same_v<T, std::vector<ClipPlane>>) {
                return str_cat("up to ", ClipSettings::kMaxPlanes, " planes");
            } else if constexpr (std::is_same_v<T, std::optional<CropBox>>) {
                return "null or a box with min below max";
            } else if constexpr (std::is_same_v<T, TransferFunction1D>) {
                return "[] or at least 2 points of distinct values";
            } else {
                static_assert(std::is_same_v<T, TransferFunction2D>);
                return "widgets";
            }
        },
        p.field);
}

template <typename Root>
std::string default_text_of(const Parameter<Root>& p) {
    std::string text = std::visit(
        [&](auto field) -> std::string {
            using T = FieldType<Root, decltype(field)>;
            T v = p.template default_value<T>();
            if constexpr (std::is_same_v<T, float>) {
                return number_text(v);
            } else if constexpr (std::is_same_v<T, std::optional<float>>) {
                return v ? number_text(*v) : "null";
            } else if constexpr (std::is_same_v<T, int>) {
                return str_cat(v);
            } else if constexpr (std::is_same_v<T, bool>) {
                return v ? "true" : "false";
            } else if constexpr (kIsName<T>) {
                return std::string(to_string(v));
            } else if constexpr (std::is_same_v<T, Rgb>) {
                return numbers_text(v.r, v.g, v.b);
            } else if constexpr (std::is_same_v<T, Rgba>) {
                return numbers_text(v.r, v.g, v.b, v.a);
            } else if constexpr (std::is_same_v<T, std::optional<LookAt>>) {
                return v ? "a camera" : "null";
            } else if constexpr (std::is_same_v<T, std::vector<ClipPlane>>) {
                return v.empty() ? "[]" : "planes";
            } else if constexpr (std::is_same_v<T, std::optional<CropBox>>) {
                return v ? "a box" : "null";
            } else {
                return v.empty() ? "[]" : "a function";
            }
        },
        p.field);
    return p.default_note.empty() ? text : str_cat(text, " (", p.default_note, ")");
}

template <typename Root>
const Parameter<Root>& find(std::span<const Parameter<Root>> table,
                            std::string_view path) {
    for (const Parameter<Root>& p : table)
        if (p.path == path) return p;
    throw Error(str_cat("no scene parameter '", path, "'"));
}

template <typename Root>
void list(std::string& out, std::string_view prefix,
          std::span<const Parameter<Root>> table) {
    for (const Parameter<Root>& p : table) {
        std::string key = str_cat("  ", prefix, p.path);
        key.resize(std::max<std::size_t>(key.size() + 1, 40), ' ');
        out += str_cat(key, p.help, ": ", accepted_values_of(p), ", default ",
                       default_text_of(p), "\n");
    }
}

}  // namespace

std::span<const SceneParameter> scene_parameters() { return kSceneParameters; }
std::span<const WidgetParameter> widget_parameters() { return kWidgetParameters; }

const SceneParameter& scene_parameter(std::string_view path) {
    return find(scene_parameters(), path);
}
const WidgetParameter& widget_parameter(std::string_view path) {
    return find(widget_parameters(), path);
}

std::string accepted_values(const SceneParameter& p) { return accepted_values_of(p); }
std::string accepted_values(const WidgetParameter& p) { return accepted_values_of(p); }
std::string default_text(const SceneParameter& p) { return default_text_of(p); }
std::string default_text(const WidgetParameter& p) { return default_text_of(p); }

std::string scene_parameter_listing() {
    std::string out;
    list(out, "", scene_parameters());
    list(out, "transfer_function_2d[].", widget_parameters());
    return out;
}

}  // namespace volvis
