// Shared by the tests of CellRanges and MinMaxGrid: a cell's range taken straight from
// the definition of its Bernstein coefficients.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "volvis/render/cell_ranges.h"
#include "volvis/render/lookup_tables.h"
#include "volvis/volume/volume.h"

namespace volvis::testing {

// The range of the Bernstein coefficients of the reconstruction in cell `cell`: per axis
// each coefficient as weights of the cell's taps (clamped into the volume), their tensor
// products summed in double precision; [-inf, inf] if a tap is NaN.
inline ValueRange bernstein_range(const Volume& v, FilterTaps taps, float a, Vec3i cell) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const bool cubic = taps == FilterTaps::Cubic;
    const int n = cubic ? 4 : 2, first = cubic ? -1 : 0;
    // Coefficient i of a cell along an axis, as weights of its taps: the lower corner,
    // v1 - a/3 (v2 - v0), v2 + a/3 (v3 - v1) and the upper corner for the cubic.
    const double q = double(a) / 3.0;
    const double cubic_weights[4][4] = {
        {0, 1, 0, 0}, {q, 1, -q, 0}, {0, -q, 1, q}, {0, 0, 1, 0}};
    const double corner_weights[4][4] = {{1, 0}, {0, 1}};
    const auto& m = cubic ? cubic_weights : corner_weights;
    const Vec3i d = v.dims();
    auto tap = [&](int axis, int t) {
        return std::clamp(cell[axis] + first + t, 0, d[axis] - 1);
    };
    double lo = kInf, hi = -kInf;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                double b = 0;
                for (int tz = 0; tz < n; ++tz)
                    for (int ty = 0; ty < n; ++ty)
                        for (int tx = 0; tx < n; ++tx) {
                            const double w = m[i][tx] * m[j][ty] * m[k][tz];
                            const float value =
                                v.value(tap(0, tx), tap(1, ty), tap(2, tz));
                            if (std::isnan(value)) return {-kInf, kInf};
                            if (w != 0) b += w * double(value);
                        }
                lo = std::min(lo, b), hi = std::max(hi, b);
            }
    return {float(lo), float(hi)};
}

}  // namespace volvis::testing
