// A 2D transfer function over (data value, gradient magnitude) made of Levoy triangle
// widgets (Levoy 1988; the VolVis assignment's triangle widget).
#pragma once

#include <vector>

#include "volvis/util/color.h"

namespace volvis {

// The triangle has its apex at (base, 0) and opens upwards: at gradient magnitude g its
// half-width in data value is radius * g / max_gradient, where max_gradient is the largest
// gradient magnitude of the volume. Opacity is `opacity` on the apex line (value == base),
// falls linearly to 0 at the triangle's sides, and is 0 outside [gradient_min, gradient_max].
struct TriangleWidget {
    float base = 0.f;
    float radius = 1.f;  // > 0, data units, at max_gradient
    float gradient_min = 0.f;
    float gradient_max = 1e30f;
    Rgb color{1.f, 1.f, 1.f};
    float opacity = 1.f;  // in [0, 1], per reference step
    constexpr bool operator==(const TriangleWidget&) const = default;

    // At zero gradient (or max_gradient <= 0) the width is zero and only value == base is
    // covered.
    float opacity_at(float value, float gradient, float max_gradient) const;
};

class TransferFunction2D {
  public:
    TransferFunction2D() = default;
    // Validates each widget: base finite, radius finite and > 0, 0 <= gradient_min <=
    // gradient_max (finite), colour and opacity in [0, 1]; throws Error. No widgets is
    // the empty (unset) function.
    explicit TransferFunction2D(std::vector<TriangleWidget> widgets);

    const std::vector<TriangleWidget>& widgets() const { return widgets_; }
    bool empty() const { return widgets_.empty(); }

    // Where widgets overlap, opacities combine as independent layers, a = 1 - prod(1 - a_i),
    // and the colour is the opacity-weighted mean of the widget colours. Transparent
    // black where no widget covers the point.
    Rgba evaluate(float value, float gradient, float max_gradient) const;

    bool operator==(const TransferFunction2D&) const = default;

  private:
    std::vector<TriangleWidget> widgets_;
};

}  // namespace volvis
