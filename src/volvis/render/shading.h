// Local illumination and illustrative opacity modulation at one sample. Gradients are in
// world space; `to_eye` is the unit vector from the sample towards the viewer, `to_light`
// the unit vector towards the directional light (light_direction()).
#pragma once

#include "volvis/scene/scene.h"
#include "volvis/util/color.h"
#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"

namespace volvis {

// Gradients shorter than this fraction of the volume's largest magnitude give no normal.
// It lies well above the rounding residue of gradients near a plateau (a few float
// roundings of the voxel values, under 10^-5 of the largest magnitude unless the values
// are over a hundred times their largest step), whose direction is noise, and well below
// the smallest gradient of integer data at one step of a full-range edge (a central
// difference of 1/2 against 255/2 for 8 bits: 4 x 10^-3), so that real boundaries stay
// shaded.
constexpr float kSignificantGradient = 1e-3f;

// The light's direction in the view's frame (x to the right, y up, z towards the
// viewer), unit length.
Vec3f light_direction(const LightSettings& light);

// Phong (ambient + diffuse + white specular) or Gooch tone shading of `base` lit from
// `to_light` (world space, unit length), with two-sided normals (the normal is flipped to
// face the viewer) and the result clamped to [0, 1]. Where the gradient is not longer
// than kSignificantGradient times the volume's largest magnitude `max_gradient` (0 is
// never longer) there is no normal and `base` is returned unshaded.
Rgb shade(const ShadingSettings& shading, Rgb base, Vec3f gradient, float max_gradient,
          Vec3f to_eye, Vec3f to_light);
// The same for kLanes samples, colour (red, green, blue in x, y, z) shaded in place.
void shade(const ShadingSettings& shading, simd::Vec3& color, const simd::Vec3& gradient,
           float max_gradient, const simd::Vec3& to_eye, Vec3f to_light);

// The factor the enabled enhancements scale opacity by (1 when none is enabled), each
// k_c + k_s * m^k_e: boundary with m = |grad| / max_gradient, silhouette with m = 1 - |n.v|.
float enhancement_factor(const ShadingSettings& shading, Vec3f gradient,
                         float max_gradient, Vec3f to_eye);

// True if shading or enhancement needs the gradient at a sample.
inline bool needs_gradient(const ShadingSettings& s) {
    return s.model != ShadingModel::None || s.boundary.enabled || s.silhouette.enabled;
}

}  // namespace volvis
