// Tick marks for the editors' axes: round values ("nice numbers", Heckbert, Graphics Gems
// 1990) at a step of 1, 2 or 5 times a power of ten, so that labels read 0, 500, 1000
// rather than 0, 437.3, 874.6.
#pragma once

#include <string>
#include <vector>

namespace volvis::viewer {

struct AxisTicks {
    float step = 0.f;           // between neighbouring ticks
    std::vector<float> values;  // ascending, every one within [lo, hi]
};

// About `target_count` ticks (at least 2) over [lo, hi]: the multiples of the nice step
// that lie within the interval. An empty or inverted interval has no ticks.
AxisTicks nice_ticks(float lo, float hi, int target_count);

// The label of a tick value with as many decimals as the step needs ("1000", "0.25",
// "-0.5"), and "0" rather than "-0", "0.0" or "1e-08" for a tick at zero.
std::string tick_label(float value, float step);

}  // namespace volvis::viewer
