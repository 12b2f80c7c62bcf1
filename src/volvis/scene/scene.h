// Scene: everything that decides the image besides the volume itself. The command line, the
// viewer and JSON files all build one of these; the renderer only reads it.
//
// The member initialisers below are the defaults. Each field's JSON key, command-line flag,
// valid range and help are in the table of scene_parameters.cpp, not here.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"
#include "volvis/util/color.h"
#include "volvis/util/vecmath.h"

namespace volvis {

enum class RenderMode {
    Slicer,
    Mip,
    Composite,
    Isosurface,
    TransferFunction2D,
    PathTrace
};
enum class Interpolation { Nearest, Linear, Cubic };
enum class Projection { Orthographic, Perspective };
enum class ShadingModel { None, Phong, Gooch };

// Command-line and JSON names: "slicer", "mip", "composite", "iso", "tf2d", "pathtrace";
// "nearest",
// "linear", "cubic"; "orthographic", "perspective"; "none", "phong", "gooch".
std::string_view to_string(RenderMode mode);
std::string_view to_string(Interpolation interpolation);
std::string_view to_string(Projection projection);
std::string_view to_string(ShadingModel model);
// Each parse_ throws Error listing the known names, e.g.
// "unknown render mode 'foo' (known: slicer, mip, composite, iso, tf2d)".
RenderMode parse_render_mode(std::string_view name);
Interpolation parse_interpolation(std::string_view name);
Projection parse_projection(std::string_view name);
ShadingModel parse_shading_model(std::string_view name);
// Every name, in the order of the enum's values: known_names<Projection>() is
// {"orthographic", "perspective"}.
template <typename Enum>
std::vector<std::string_view> known_names();
template <>
std::vector<std::string_view> known_names<RenderMode>();
template <>
std::vector<std::string_view> known_names<Interpolation>();
template <>
std::vector<std::string_view> known_names<Projection>();
template <>
std::vector<std::string_view> known_names<ShadingModel>();

// An explicit camera in world coordinates (millimetres or whatever the spacing is in, with
// the voxel centres spanning [0, (dims - 1) * spacing]).
struct LookAt {
    Vec3f eye, target, up{0.f, 0.f, 1.f};
    constexpr bool operator==(const LookAt&) const = default;
};

struct ViewSettings {
    Projection projection = Projection::Orthographic;
    // Orbit about the volume centre: azimuth turns about the volume's z axis, elevation lifts
    // the eye towards +z, roll turns the image about the view direction. All zero looks along
    // +y with z up. For a volume in a patient's frame the orbit turns about the patient's
    // axes instead, all zero looking from anterior with superior up (anatomical_view()).
    float azimuth = 0.f, elevation = 0.f, roll = 0.f;  // degrees
    float zoom = 1.f;                                  // 2 shows the volume twice as big
    float field_of_view = 30.f;     // vertical, degrees, perspective only
    std::optional<LookAt> look_at;  // replaces the orbit when set
    // The image flipped left-right (the camera's right negated, before the roll), as the
    // view of a volume in a left-handed patient frame must be: the renderer's frame
    // (voxel index times spacing) is right-handed, so no turn of the camera shows such a
    // patient from anterior with the left on the viewer's right. anatomical_view() sets
    // it for a direction matrix of negative determinant.
    bool mirror = false;
    bool operator==(const ViewSettings&) const = default;
};

struct SamplingSettings {
    Interpolation interpolation = Interpolation::Linear;
    float cubic_a = -0.75f;  // Keys kernel parameter
    // Tri-cubic gradients (the derivative of the cubic reconstruction) instead of tri-linearly
    // interpolated central differences; only with cubic interpolation.
    bool cubic_gradient = false;
    // Distance between samples along a ray, in voxels of the smallest spacing. 1 is one
    // sample per voxel; transfer-function opacities are defined for a step of 1.
    float step = 1.f;
    bool jitter = false;  // offset each ray's first sample by a per-pixel hash
    // 1D compositing classifies each segment between two samples by the values at its
    // ends (pre-integration, PreintegrationTable) instead of each sample alone: thin
    // features stay smooth at a step of one voxel. On by default; off, each sample is
    // classified alone (the pre-integration section of docs/performance.md gives its
    // cost and what it buys).
    bool preintegration = true;
    float early_termination = 0.95f;  // stop a ray once its opacity reaches this
    bool operator==(const SamplingSettings&) const = default;
};

struct SlicerSettings {
    bool use_transfer_function = false;  // false: grey values over the volume's range
    bool operator==(const SlicerSettings&) const = default;
};

struct MipSettings {
    bool use_transfer_function = false;  // false: grey ramp over the volume's range
    bool operator==(const MipSettings&) const = default;
};

struct IsoSettings {
    std::optional<float> value;  // unset: the middle of the volume's range
    Rgb color{0.9f, 0.85f, 0.75f};
    float tolerance = 0.01f;  // bisection stops within this many voxels of the surface
    bool operator==(const IsoSettings&) const = default;
};

struct PhongParameters {
    float ka = 0.1f, kd = 0.7f, ks = 0.2f, shininess = 100.f;
    bool operator==(const PhongParameters&) const = default;
};

// Gooch et al. 1998: k_cool = (0, 0, b) + alpha * k_d, k_warm = (y, y, 0) + beta * k_d.
struct GoochParameters {
    float b = 0.4f, y = 0.4f, alpha = 0.2f, beta = 0.6f;
    bool operator==(const GoochParameters&) const = default;
};

// Rheingans & Ebert 2001: opacity *= k_c + k_s * m^k_e. Boundary enhancement takes m =
// |grad| normalised to [0, 1] by the volume's largest gradient magnitude (its factors are
// k_gc, k_gs, k_ge in scene files), silhouette enhancement m = 1 - |n . v| (k_sc, k_ss, k_se).
struct OpacityEnhancement {
    bool enabled = false;
    float k_c = 0.f, k_s = 1.f, k_e = 1.f;
    bool operator==(const OpacityEnhancement&) const = default;
};

// A light fixed to the camera, its direction from the volume in the view's frame:
// azimuth turns it to the right of the view direction (towards the viewer), elevation
// lifts it towards the image's up; 0, 0 is a headlight. The default is a key light above
// and to the left of the viewer, as Gooch et al. 1998 place it, so that surfaces turned
// away from it take the cool tone. A distance of 0 makes it directional; a positive one
// places a point light that many half diagonals of the volume from its centre in that
// direction, from which shadows are cast (Phong and Gooch keep the direction).
struct LightSettings {
    float azimuth = -30.f, elevation = 30.f;  // degrees
    float distance = 0.f;
    bool operator==(const LightSettings&) const = default;
};

// Volumetric shadows: a shaded sample's colour is scaled by 1 - strength (1 - T), T the
// transmittance of the volume from it towards the light (see lighting_volume.h).
struct ShadowSettings {
    bool enabled = false;
    float strength = 1.f;
    bool operator==(const ShadowSettings&) const = default;
};

// Ambient occlusion: a shaded sample's colour is scaled by 1 - strength * occlusion, the
// occlusion of the neighbourhood within `radius` voxels (see ambient_occlusion.h).
struct AmbientOcclusionSettings {
    float strength = 0.f;  // 0: off
    float radius = 4.f;
    bool operator==(const AmbientOcclusionSettings&) const = default;
};

struct ShadingSettings {
    ShadingModel model = ShadingModel::Phong;
    LightSettings light;
    PhongParameters phong;
    GoochParameters gooch;
    OpacityEnhancement boundary, silhouette;
    ShadowSettings shadows;
    AmbientOcclusionSettings ambient_occlusion;
    // Whether shadows or ambient occlusion scale the shaded colours.
    bool lit_by_volume() const {
        return shadows.enabled || ambient_occlusion.strength > 0.f;
    }
    bool operator==(const ShadingSettings&) const = default;
};

// A plane n . x = distance in world coordinates that cuts away the side its normal points
// to (n . x > distance), as ParaView's Clip with Invert does; n need not be unit length.
struct ClipPlane {
    Vec3f normal{1.f, 0.f, 0.f};
    float distance = 0.f;
    bool operator==(const ClipPlane&) const = default;
};

// An axis-aligned box in world coordinates outside which the volume is cut away.
struct CropBox {
    Vec3f min, max;
    bool operator==(const CropBox&) const = default;
};

// Cuts that remove parts of the volume before it is sampled, in every mode.
struct ClipSettings {
    static constexpr std::size_t kMaxPlanes = 6;
    std::vector<ClipPlane> planes;  // at most kMaxPlanes
    std::optional<CropBox> crop;
    // How the faces the cuts expose are shaded in compositing and where they cap an
    // isosurface: from the volume's gradient as anywhere else, or flat, the first sample
    // behind a cut face (the cap) with the normal of its plane (as ParaView and 3D Slicer
    // can).
    bool flat_faces = false;
    bool active() const { return !planes.empty() || crop.has_value(); }
    bool operator==(const ClipSettings&) const = default;
};

// Physically based rendering of the 1D transfer function's medium (RenderMode::PathTrace):
// single scattering of a key light (shading.light's direction, with shadows) and of a
// uniform environment, converging over samples per pixel. A sample's extinction is
// sigma_t = -ln(1 - opacity) per reference step (one voxel of the smallest spacing), so
// that light crosses a region as compositing's corrected opacities let it; its colour is
// the single-scattering albedo. Light that no sample scatters shows the background.
struct PathTraceSettings {
    int samples = 32;  // per pixel
    int seed = 0;      // the same seed gives the same image, whatever the thread count
    // Henyey-Greenstein mean cosine of scattering: > 0 forward, 0 isotropic, < 0 back.
    float anisotropy = 0.f;
    // The key light's radiance times its solid angle (irradiance on a surface facing it),
    // and the environment's radiance, white, from every direction.
    float light_intensity = 8.f, environment_intensity = 0.5f;
    bool operator==(const PathTraceSettings&) const = default;
};

struct ImageSettings {
    // 0 x 0: square and as many pixels wide as the volume's diagonal is voxels long.
    int width = 0, height = 0;
    Rgba background{0.f, 0.f, 0.f, 1.f};
    bool operator==(const ImageSettings&) const = default;
};

struct Scene {
    RenderMode mode = RenderMode::Composite;
    ViewSettings view;
    SamplingSettings sampling;
    SlicerSettings slicer;
    MipSettings mip;
    // Unset (empty) transfer functions are filled from presets for the volume at render time:
    // "tudelft" in 1D, one widget on the upper half of the range in 2D.
    TransferFunction1D transfer_function;
    TransferFunction2D transfer_function_2d;
    IsoSettings iso;
    ShadingSettings shading;
    ClipSettings clip;
    PathTraceSettings pathtrace;
    ImageSettings image;
    bool operator==(const Scene&) const = default;
};

// Whether the scene composites pre-integrated segments (SamplingSettings).
inline bool preintegrates(const Scene& scene) {
    return scene.mode == RenderMode::Composite && scene.sampling.preintegration;
}

}  // namespace volvis
