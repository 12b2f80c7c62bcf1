// Local illumination and illustrative opacity modulation at one sample. Gradients are in
// world space; `to_eye` is the unit vector from the sample towards the viewer, `to_light`
// the unit vector towards the directional light (light_direction()).
#pragma once

#include "volvis/scene/scene.h"
#include "volvis/util/color.h"
#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"

namespace volvis {

// The light's direction in the view's frame (x to the right, y up, z towards the
// viewer), unit length.
Vec3f light_direction(const LightSettings& light);

// Phong (ambient + diffuse + white specular) or Gooch tone shading of `base`, with
// two-sided normals (the normal is flipped to face the viewer) and the result clamped to
// [0, 1]. Where the gradient vanishes there is no normal and `base` is returned unshaded.
Rgb shade(const ShadingSettings& shading, Rgb base, Vec3f gradient, Vec3f to_eye,
          Vec3f to_light);
// The same for kLanes samples, colour (red, green, blue in x, y, z) shaded in place.
void shade(const ShadingSettings& shading, simd::Vec3& color, const simd::Vec3& gradient,
           const simd::Vec3& to_eye, Vec3f to_light);

// The factor the enabled enhancements scale opacity by (1 when none is enabled), each
// k_c + k_s * m^k_e: boundary with m = |grad| / max_gradient, silhouette with m = 1 - |n.v|.
float enhancement_factor(const ShadingSettings& shading, Vec3f gradient,
                         float max_gradient, Vec3f to_eye);

// True if shading or enhancement needs the gradient at a sample.
inline bool needs_gradient(const ShadingSettings& s) {
    return s.model != ShadingModel::None || s.boundary.enabled || s.silhouette.enabled;
}

}  // namespace volvis
