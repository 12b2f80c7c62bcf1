// Pre-integrated classification (Engel, Kraus and Ertl 2001): the colour and opacity of a
// whole ray segment between two samples, as a function of the values at its front and
// back, tabulated once per transfer function and step. The value is taken to vary
// linearly along the segment, so a thin feature whose values lie between two samples is
// composited even where no sample lands on it: what removes the wood grain of coarse
// steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/util/color.h"

namespace volvis {

class PreintegrationTable {
  public:
    // Entries per axis. The table quantises the transfer function's domain [lo, hi] to
    // this many values: exact for 8-bit data over its range, steps of (hi - lo) / 255 for
    // wider types (12.8 units on the CT head's 0..3272).
    static constexpr int kSize = 256;

    PreintegrationTable() = default;
    // The segments of length `step` (in reference steps, for which the function's
    // opacities are defined) between values in [lo, hi]. The integrals are taken over
    // kOversampling evaluations of `tf` per table interval, so the piecewise-linear
    // function is integrated, not its quantised samples.
    PreintegrationTable(const TransferFunction1D& tf, float lo, float hi, float step);

    bool empty() const { return entries_.empty(); }

    // The table position of `value`: entry i lies at lo + i (hi - lo) / (kSize - 1);
    // clamped to the table, NaN at 0.
    float position(float value) const {
        const float f = (value - lo_) * scale_;
        if (!(f > 0.f)) return 0.f;
        return std::min(f, float(kSize - 1));
    }
    // The segment from a value at table position `front` to one at `back`: its colour
    // (the extinction-weighted mean of the function's colours along it) and its opacity,
    // interpolated bilinearly between the four entries around the positions, which
    // makes the error of quantising the values second order. The colours are
    // interpolated weighted by opacity, as the composited colour is.
    Rgba at(float front, float back) const {
        const int i = std::min(int(front), kSize - 2), j = std::min(int(back), kSize - 2);
        const float fx = front - float(i), fy = back - float(j);
        const Rgba* row = &entries_[std::size_t(i) * kSize + std::size_t(j)];
        // Nested lerps, exact where the entries agree (an opaque run stays opaque).
        auto interpolate = [&](auto channel) {
            return std::lerp(std::lerp(channel(row[0]), channel(row[1]), fy),
                             std::lerp(channel(row[kSize]), channel(row[kSize + 1]), fy),
                             fx);
        };
        const float alpha = interpolate([](const Rgba& e) { return e.a; });
        if (!(alpha > 0.f)) return {};
        const float r = interpolate([](const Rgba&e) { return e.r * e.a; }),
                    g = interpolate([](const Rgba&e) { return e.g * e.a; }),
                    b = interpolate([](const Rgba&e) { return e.b * e.a; });
        return {r / alpha, g / alpha, b / alpha, alpha};
    }
    // Entry (front, back) itself.
    const Rgba& entry(int front, int back) const {
        return entries_[std::size_t(front) * kSize + std::size_t(back)];
    }

    static constexpr int kOversampling = 16;

  private:
    float lo_ = 0.f, scale_ = 0.f;
    std::vector<Rgba> entries_;
};

}  // namespace volvis
