#include "volvis/viewer/axis_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace volvis::viewer {

namespace {

// The nice number (1, 2 or 5 times a power of ten) nearest to x > 0.
double nice_step(double x) {
    double power = std::pow(10.0, std::floor(std::log10(x)));
    double fraction = x / power;  // in [1, 10)
    double nice = fraction < 1.5   ? 1.0
                  : fraction < 3.5 ? 2.0
                  : fraction < 7.5 ? 5.0
                                   : 10.0;
    return nice * power;
}

}  // namespace

AxisTicks nice_ticks(float lo, float hi, int target_count) {
    AxisTicks ticks;
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
    double step = nice_step((double(hi) - double(lo)) / std::max(target_count - 1, 1));
    ticks.step = float(step);
    // Multiples of the step from the first at or above lo; the small slack keeps a tick
    // that lands on an end despite rounding.
    double slack = 1e-6 * step;
    for (double k = std::ceil((lo - slack) / step); k * step <= hi + slack; k += 1.0)
        ticks.values.push_back(float(std::clamp(k * step, double(lo), double(hi))));
    return ticks;
}

std::string tick_label(float value, float step) {
    // Decimals enough to tell neighbouring ticks apart: none for steps of 1 or more.
    int decimals =
        step >= 1.f || step <= 0.f ? 0 : int(std::ceil(-std::log10(double(step)) - 1e-6));
    if (std::abs(value) < 0.5f * step) return "0";  // not "-0", "0.0" or 1e-08
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", decimals, double(value));
    return text;
}

}  // namespace volvis::viewer
