// A 1D transfer function: piecewise-linear RGBA over the data value, given by control points
// in data units. The renderer samples it into a lookup table once per frame.
#pragma once

#include <string_view>
#include <vector>

#include "volvis/util/color.h"
#include "volvis/volume/volume.h"

namespace volvis {

struct ControlPoint {
    float value = 0.f;  // data value
    Rgba color;         // opacity is per reference step (see Scene)
    constexpr bool operator==(const ControlPoint&) const = default;
};

class TransferFunction1D {
  public:
    TransferFunction1D() = default;
    // Points are sorted by value; throws Error if fewer than 2, a value is not finite, a colour
    // component lies outside [0, 1], or two points share a value.
    explicit TransferFunction1D(std::vector<ControlPoint> points);

    const std::vector<ControlPoint>& points() const { return points_; }
    bool empty() const { return points_.empty(); }

    // Linear interpolation between the neighbouring points; constant beyond the end points.
    // Transparent black for an empty function or a NaN value.
    Rgba evaluate(float value) const;

    // n evenly spaced samples of evaluate() over [lo, hi], entry i at lo + i (hi - lo)/(n - 1).
    // n == 1 gives evaluate(lo); throws Error if n < 1 or hi < lo.
    std::vector<Rgba> lookup_table(float lo, float hi, int n) const;

    bool operator==(const TransferFunction1D&) const = default;

  private:
    std::vector<ControlPoint> points_;
};

// Named presets, laid over the volume's value range:
//   "tudelft"  the TU Delft course test function: transparent from the minimum to 95,
//              (1,1,1,0.10) at 210, opaque white at the maximum;
//   "tue"      the TU/e course test function: transparent at 0 and 40, (1,0.666,0,1) at 75,
//              (0,0,0,0.5) at 103, transparent at 205;
//   "ct-bone", "ct-skin" for CT in raw 12-bit scanner units (CThead: 0..3272, bone above
//              about 1200, skin and soft tissue about 500-900), scaled onto other ranges;
//   "grey"     a linear ramp from transparent black at the minimum to opaque white at the
//              maximum.
// Each is restricted to the range: points outside it are dropped and the range ends get
// the value the function has there (see the .cpp for examples). A range with min == max
// is widened to one data unit; a non-finite or inverted range throws Error.
// Throws Error for an unknown name, listing the known ones.
TransferFunction1D transfer_function_preset(std::string_view name, ValueRange range);
std::vector<std::string_view> transfer_function_preset_names();

// The usual CT look at given values (data units): air clear, soft tissue faint from
// `skin` (transparent there, 0.02 at 1.3 skin), bone bright and nearly opaque from
// `bone` (0.05 there, 0.6 at 1.2 bone) up to 0.9 at `top`. What the benchmarks and the
// renderer's tests show the CT-like phantom and the CT head with.
TransferFunction1D ct_transfer_function(float skin, float bone, float top);

}  // namespace volvis
