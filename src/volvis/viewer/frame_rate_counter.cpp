#include "volvis/viewer/frame_rate_counter.h"

#include <algorithm>
#include <cmath>

#include "volvis/util/error.h"

namespace volvis::viewer {

void FrameRateCounter::shown(double now) {
    times_.push_back(now);
    // Older times can never count again: rate() is asked about the present or later.
    while (!times_.empty() && times_.front() <= now - window_seconds_) times_.pop_front();
}

double FrameRateCounter::rate(double now) const {
    auto recent = std::count_if(times_.begin(), times_.end(), [&](double t) {
        return t > now - window_seconds_ && t <= now;
    });
    return double(recent) / window_seconds_;
}

std::string FrameRateCounter::label(double now) const {
    double per_second = rate(now);
    if (per_second == 0.0) return "idle";
    // Fewer than one a second still rounds to one, not to "0 frames/s".
    long rounded = std::max(1L, std::lround(per_second));
    return str_cat(rounded, rounded == 1 ? " frame/s" : " frames/s");
}

}  // namespace volvis::viewer
