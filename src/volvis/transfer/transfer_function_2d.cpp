#include "volvis/transfer/transfer_function_2d.h"

#include <cmath>

#include "volvis/util/error.h"

namespace volvis {

namespace {

bool is_unit(float c) { return c >= 0.f && c <= 1.f; }  // false for NaN

void validate(const TriangleWidget& w, std::size_t index) {
    auto fail = [&](std::string_view problem) {
        throw Error("2D transfer function", str_cat("widget ", index, ": ", problem));
    };
    if (!std::isfinite(w.base)) fail("base is not finite");
    if (!(w.radius > 0.f) || !std::isfinite(w.radius)) fail("radius must be positive");
    if (!(w.gradient_min >= 0.f) || !std::isfinite(w.gradient_max) ||
        w.gradient_max < w.gradient_min)
        fail("gradient range must satisfy 0 <= gradient_min <= gradient_max");
    if (!is_unit(w.color.r) || !is_unit(w.color.g) || !is_unit(w.color.b))
        fail("colour has a component outside [0, 1]");
    if (!is_unit(w.opacity)) fail("opacity must be within [0, 1]");
}

}  // namespace

float TriangleWidget::opacity_at(float value, float gradient, float max_gradient) const {
    // Written so that NaN inputs fail the tests and give 0.
    if (!(gradient >= gradient_min && gradient <= gradient_max)) return 0.f;
    float distance = std::abs(value - base);
    float half_width = max_gradient > 0.f ? radius * gradient / max_gradient : 0.f;
    // At zero width (zero gradient) only the apex itself is covered, as in Levoy 1988.
    if (!(half_width > 0.f)) return distance == 0.f ? opacity : 0.f;
    return distance < half_width ? opacity * (1.f - distance / half_width) : 0.f;
}

TransferFunction2D::TransferFunction2D(std::vector<TriangleWidget> widgets)
    : widgets_(std::move(widgets)) {
    for (std::size_t i = 0; i < widgets_.size(); ++i) validate(widgets_[i], i);
}

Rgba TransferFunction2D::evaluate(float value, float gradient, float max_gradient) const {
    float transparency = 1.f, weight = 0.f;
    Rgb weighted{};
    for (const TriangleWidget& w : widgets_) {
        float a = w.opacity_at(value, gradient, max_gradient);
        if (a <= 0.f) continue;
        transparency *= 1.f - a;
        weight += a;
        weighted = {weighted.r + a * w.color.r, weighted.g + a * w.color.g,
                    weighted.b + a * w.color.b};
    }
    if (weight == 0.f) return {};
    return {weighted.r / weight, weighted.g / weight, weighted.b / weight,
            1.f - transparency};
}

}  // namespace volvis
