#include "volvis/render/shading.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace volvis {

namespace {

// The shading models, written once for one sample (F = float) and for kLanes lanes
// (F = simd::Float) with the lane-wise functions of simd.h.
template <typename F>
struct Color {
    F r, g, b;
};

template <typename F>
F clamp01(F v) {
    return simd::min(simd::max(v, F{} + 0.f), F{} + 1.f);
}

template <typename F>
Color<F> phong(const PhongParameters& p, const Color<F>& base, F n_dot_l, F n_dot_v,
               F l_dot_v) {
    // The light reflected about n, R = 2 (n.l) n - l, makes with the view direction the
    // cosine R.v = 2 (n.l)(n.v) - l.v; it is lit only from in front (n.l > 0).
    const auto lit = n_dot_l > 0.f;
    F r_dot_v = simd::select(lit, simd::max(2.f * n_dot_l * n_dot_v - l_dot_v, F{} + 0.f),
                             F{} + 0.f);
    F diffuse = p.ka + p.kd * simd::max(n_dot_l, F{} + 0.f);
    F specular = p.ks * simd::pow(r_dot_v, p.shininess);
    return {clamp01(base.r * diffuse + specular), clamp01(base.g * diffuse + specular),
            clamp01(base.b * diffuse + specular)};
}

template <typename F>
Color<F> gooch(const GoochParameters& p, const Color<F>& base, F n_dot_l) {
    // k_cool = (0, 0, b) + alpha k_d, k_warm = (y, y, 0) + beta k_d, blended by (1 +
    // n.l)/2: cool where the surface turns away from the light.
    F t = 0.5f * (1.f + n_dot_l);
    Color<F> cool{p.alpha * base.r, p.alpha * base.g, p.b + p.alpha * base.b};
    Color<F> warm{p.y + p.beta * base.r, p.y + p.beta * base.g, p.beta * base.b};
    return {clamp01(t * warm.r + (1.f - t) * cool.r),
            clamp01(t * warm.g + (1.f - t) * cool.g),
            clamp01(t * warm.b + (1.f - t) * cool.b)};
}

// Two-sided: whichever way the gradient points, the surface faces the viewer (the
// normal is the gradient's direction or its opposite, whichever has n.v >= 0). The
// caller keeps `base` where the gradient is not significant.
template <typename F>
Color<F> shade_lit(const ShadingSettings& shading, const Color<F>& base, F g_dot_eye,
                   F g_dot_light, F magnitude, F l_dot_v) {
    F facing = simd::select(g_dot_eye < 0.f, F{} - 1.f, F{} + 1.f) / magnitude;
    F n_dot_v = g_dot_eye * facing, n_dot_l = g_dot_light * facing;
    if (shading.model == ShadingModel::Phong)
        return phong(shading.phong, base, n_dot_l, n_dot_v, l_dot_v);
    return gooch(shading.gooch, base, n_dot_l);
}

}  // namespace

Vec3f light_direction(const LightSettings& light) {
    const float degrees = std::numbers::pi_v<float> / 180.f;
    const float az = light.azimuth * degrees, el = light.elevation * degrees;
    return {std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
}

Rgb shade(const ShadingSettings& shading, Rgb base, Vec3f gradient, float max_gradient,
          Vec3f to_eye, Vec3f to_light) {
    float magnitude = length(gradient);
    if (shading.model == ShadingModel::None ||
        !(magnitude > kSignificantGradient * max_gradient))
        return base;
    Color<float> c =
        shade_lit(shading, Color<float>{base.r, base.g, base.b}, dot(gradient, to_eye),
                  dot(gradient, to_light), magnitude, dot(to_light, to_eye));
    return {c.r, c.g, c.b};
}

void shade(const ShadingSettings& shading, simd::Vec3& color, const simd::Vec3& gradient,
           float max_gradient, const simd::Vec3& to_eye, Vec3f to_light) {
    if (shading.model == ShadingModel::None) return;
    simd::Float magnitude = simd::sqrt(simd::dot(gradient, gradient));
    const simd::Vec3 light{simd::splat(to_light.x), simd::splat(to_light.y),
                           simd::splat(to_light.z)};
    Color<simd::Float> c =
        shade_lit(shading, Color<simd::Float>{color.x, color.y, color.z},
                  simd::dot(gradient, to_eye), simd::dot(gradient, light), magnitude,
                  simd::dot(light, to_eye));
    simd::Mask lit = magnitude > kSignificantGradient * max_gradient;
    color = {simd::select(lit, c.r, color.x), simd::select(lit, c.g, color.y),
             simd::select(lit, c.b, color.z)};
}

float enhancement_factor(const ShadingSettings& shading, Vec3f gradient,
                         float max_gradient, Vec3f to_eye) {
    float factor = 1.f;
    float magnitude = length(gradient);
    if (shading.boundary.enabled) {
        const OpacityEnhancement& b = shading.boundary;
        float normalised =
            max_gradient > 0.f ? std::min(magnitude / max_gradient, 1.f) : 0.f;
        factor *= b.k_c + b.k_s * std::pow(normalised, b.k_e);
    }
    if (shading.silhouette.enabled) {
        const OpacityEnhancement& s = shading.silhouette;
        // No gradient, no surface to see edge-on: treat it as facing the viewer.
        float n_dot_v =
            magnitude > 0.f ? std::abs(dot(gradient, to_eye)) / magnitude : 1.f;
        factor *= s.k_c + s.k_s * std::pow(1.f - n_dot_v, s.k_e);
    }
    return factor;
}

}  // namespace volvis
