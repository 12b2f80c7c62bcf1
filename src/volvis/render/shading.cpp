#include "volvis/render/shading.h"

#include <algorithm>
#include <cmath>

namespace volvis {

namespace {

Rgb clamp01(Rgb c) {
    return {std::clamp(c.r, 0.f, 1.f), std::clamp(c.g, 0.f, 1.f),
            std::clamp(c.b, 0.f, 1.f)};
}

Rgb phong(const PhongParameters& p, Rgb base, float n_dot_l) {
    // With the light at the eye, the reflected light direction R makes an angle with the
    // view direction whose cosine is 2 (n.l)^2 - 1.
    float r_dot_v = std::max(2.f * n_dot_l * n_dot_l - 1.f, 0.f);
    float diffuse = p.ka + p.kd * n_dot_l;
    float specular = p.ks * std::pow(r_dot_v, p.shininess);
    return clamp01({base.r * diffuse + specular, base.g * diffuse + specular,
                    base.b * diffuse + specular});
}

Rgb gooch(const GoochParameters& p, Rgb base, float n_dot_l) {
    // k_cool = (0, 0, b) + alpha k_d, k_warm = (y, y, 0) + beta k_d, blended by (1 +
    // n.l)/2.
    float t = 0.5f * (1.f + n_dot_l);
    Rgb cool{p.alpha * base.r, p.alpha * base.g, p.b + p.alpha * base.b};
    Rgb warm{p.y + p.beta * base.r, p.y + p.beta * base.g, p.beta * base.b};
    return clamp01({t * warm.r + (1.f - t) * cool.r, t * warm.g + (1.f - t) * cool.g,
                    t * warm.b + (1.f - t) * cool.b});
}

}  // namespace

Rgb shade(const ShadingSettings& shading, Rgb base, Vec3f gradient, Vec3f to_eye) {
    float magnitude = length(gradient);
    if (shading.model == ShadingModel::None || magnitude == 0.f) return base;
    // Two-sided: whichever way the gradient points, the surface faces the viewer.
    float n_dot_l = std::abs(dot(gradient, to_eye)) / magnitude;
    if (shading.model == ShadingModel::Phong) return phong(shading.phong, base, n_dot_l);
    return gooch(shading.gooch, base, n_dot_l);
}

float enhancement_factor(const ShadingSettings& shading, Vec3f gradient,
                         float max_gradient, Vec3f to_eye) {
    float factor = 1.f;
    float magnitude = length(gradient);
    if (shading.boundary.enabled) {
        const BoundaryEnhancement& b = shading.boundary;
        float normalised =
            max_gradient > 0.f ? std::min(magnitude / max_gradient, 1.f) : 0.f;
        factor *= b.k_gc + b.k_gs * std::pow(normalised, b.k_ge);
    }
    if (shading.silhouette.enabled) {
        const SilhouetteEnhancement& s = shading.silhouette;
        // No gradient, no surface to see edge-on: treat it as facing the viewer.
        float n_dot_v =
            magnitude > 0.f ? std::abs(dot(gradient, to_eye)) / magnitude : 1.f;
        factor *= s.k_sc + s.k_ss * std::pow(1.f - n_dot_v, s.k_se);
    }
    return factor;
}

}  // namespace volvis
