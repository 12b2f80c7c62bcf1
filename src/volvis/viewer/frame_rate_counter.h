// FrameRateCounter: how many images the viewer showed per second lately. The rate counts
// the images shown within a recent window of time, so it falls to nothing once rendering
// stops instead of keeping the last busy value; the status line then says "idle". Time is
// passed in (seconds on any steady clock), so it is testable.
#pragma once

#include <deque>
#include <string>

namespace volvis::viewer {

class FrameRateCounter {
  public:
    explicit FrameRateCounter(double window_seconds = 1.0)
        : window_seconds_(window_seconds) {}

    // An image was shown at time `now`.
    void shown(double now);
    // Images per second over the window that ends at `now`; 0 if none was shown in it.
    double rate(double now) const;
    // The rate for the status line: "12 frames/s", "1 frame/s", or "idle".
    std::string label(double now) const;

  private:
    double window_seconds_;
    std::deque<double> times_;  // when images were shown, oldest first
};

}  // namespace volvis::viewer
