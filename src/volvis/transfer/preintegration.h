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
#include "volvis/util/simd.h"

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
    // position() on each lane.
    simd::Float position(simd::Float value) const {
        using namespace simd;
        const Float f = (value - lo_) * scale_;
        return select(f > 0.f, min(f, splat(float(kSize - 1))), splat(0.f));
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
        auto interpolate = [&](auto channel) {
            return bilinear(channel(row[0]), channel(row[1]), channel(row[kSize]),
                            channel(row[kSize + 1]), fx, fy);
        };
        const float alpha = interpolate([](const Rgba& e) { return e.a; });
        if (!(alpha > 0.f)) return {};
        const float r = interpolate([](const Rgba&e) { return e.r * e.a; }),
                    g = interpolate([](const Rgba&e) { return e.g * e.a; }),
                    b = interpolate([](const Rgba&e) { return e.b * e.a; });
        const float inverse = 1.f / alpha;
        return {r * inverse, g * inverse, b * inverse, alpha};
    }
    // at() on each lane, the arithmetic the same: red, green, blue and opacity in
    // segment[0] to segment[3] (black where the opacity is 0).
    void at(simd::Float front, simd::Float back, simd::Float segment[4]) const {
        using namespace simd;
        static_assert(sizeof(Rgba) == 4 * sizeof(float));
        const Int i = min(to_int(front), splat(kSize - 2)),
                  j = min(to_int(back), splat(kSize - 2));
        const Float fx = front - to_float(i), fy = back - to_float(j);
        const Int at = (i * kSize + j) * 4;
        const float* entries = &entries_.data()->r;
        Float e00[4], e01[4], e10[4], e11[4];
        load_lane_quads(entries, at, e00);
        load_lane_quads(entries + 4, at, e01);
        load_lane_quads(entries + 4 * kSize, at, e10);
        load_lane_quads(entries + 4 * (kSize + 1), at, e11);
        const Float alpha = bilinear(e00[3], e01[3], e10[3], e11[3], fx, fy);
        const Mask seen = alpha > 0.f;
        const Float inverse = 1.f / select(seen, alpha, splat(1.f));
        for (int c = 0; c < 3; ++c)
            segment[c] = select(seen,
                                bilinear(e00[c] * e00[3], e01[c] * e01[3],
                                         e10[c] * e10[3], e11[c] * e11[3], fx, fy) *
                                    inverse,
                                splat(0.f));
        segment[3] = select(seen, alpha, splat(0.f));
    }
    // Entry (front, back) itself.
    const Rgba& entry(int front, int back) const {
        return entries_[std::size_t(front) * kSize + std::size_t(back)];
    }

    static constexpr int kOversampling = 16;

  private:
    // Nested linear interpolations, exact where the entries agree (an opaque run stays
    // opaque): v00 to v01 along the back's axis, then across the front's. F is float
    // or simd::Float.
    template <typename F>
    static F bilinear(F v00, F v01, F v10, F v11, F fx, F fy) {
        const F low = v00 + fy * (v01 - v00), high = v10 + fy * (v11 - v10);
        return low + fx * (high - low);
    }

    float lo_ = 0.f, scale_ = 0.f;
    std::vector<Rgba> entries_;
};

}  // namespace volvis
