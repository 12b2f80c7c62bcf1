// The Henyey-Greenstein phase function (Henyey & Greenstein 1941): how a participating
// medium scatters light, by the cosine of the angle between the directions the light
// travels in before and after scattering, with mean cosine g (> 0 forward, 0 isotropic,
// < 0 backward). Densities are per steradian and integrate to 1 over the sphere.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "volvis/util/vecmath.h"

namespace volvis {

// Below this |g| the phase function is taken as isotropic, where the sampling formula
// loses its precision.
inline constexpr float kIsotropicAnisotropy = 1e-3f;

inline float henyey_greenstein(float cos_theta, float g) {
    const float denominator = 1.f + g * g - 2.f * g * cos_theta;
    return (1.f - g * g) /
           (4.f * std::numbers::pi_v<float> * denominator * std::sqrt(denominator));
}

// A unit direction distributed over the sphere with density henyey_greenstein(dot(d,
// result), g) about the unit direction d, from two numbers uniform in [0, 1). The
// density being symmetric in the two directions, d may be the direction before
// scattering or after.
inline Vec3f sample_henyey_greenstein(Vec3f d, float g, float u1, float u2) {
    float cos_theta;
    if (std::abs(g) < kIsotropicAnisotropy) {
        cos_theta = 1.f - 2.f * u1;
    } else {
        // The inverse of the cumulative distribution of the cosine.
        const float s = (1.f - g * g) / (1.f - g + 2.f * g * u1);
        cos_theta = (1.f + g * g - s * s) / (2.f * g);
    }
    cos_theta = std::clamp(cos_theta, -1.f, 1.f);
    const float sin_theta = std::sqrt(std::max(0.f, 1.f - cos_theta * cos_theta));
    const float phi = 2.f * std::numbers::pi_v<float> * u2;
    // An orthonormal basis about d (Duff et al. 2017).
    const float sign = std::copysign(1.f, d.z);
    const float a = -1.f / (sign + d.z), b = d.x * d.y * a;
    const Vec3f t{1.f + sign * d.x * d.x * a, sign * b, -sign * d.x};
    const Vec3f bt{b, sign + d.y * d.y * a, -d.y};
    return t * (sin_theta * std::cos(phi)) + bt * (sin_theta * std::sin(phi)) +
           d * cos_theta;
}

}  // namespace volvis
