#include "volvis/viewer/frame_rate_counter.h"

#include <gtest/gtest.h>

namespace volvis::viewer {
namespace {

TEST(FrameRateCounter, CountsTheImagesOfTheLastSecond) {
    FrameRateCounter counter;
    for (int i = 1; i <= 60; ++i) counter.shown(i / 60.0);
    EXPECT_DOUBLE_EQ(counter.rate(1.0 + 1e-9), 60.0);
    EXPECT_EQ(counter.label(1.0 + 1e-9), "60 frames/s");
    // Half a second later only the last 30 are within the window.
    EXPECT_DOUBLE_EQ(counter.rate(1.5 + 1e-9), 30.0);
}

TEST(FrameRateCounter, SaysIdleOnceNoImageWasShownRecently) {
    FrameRateCounter counter;
    for (int i = 1; i <= 60; ++i) counter.shown(i / 60.0);
    // 300 frames of the window loop at 60 a second, none with a new image.
    double later = 1.0 + 300 / 60.0;
    EXPECT_EQ(counter.rate(later), 0.0);
    EXPECT_EQ(counter.label(later), "idle");
    EXPECT_EQ(FrameRateCounter().label(0.0), "idle");  // nothing shown yet
}

TEST(FrameRateCounter, OneImageIsSingular) {
    FrameRateCounter counter;
    counter.shown(10.0);
    EXPECT_EQ(counter.label(10.2), "1 frame/s");
    counter.shown(10.5);
    EXPECT_EQ(counter.label(10.6), "2 frames/s");
    // A slow rate over a longer window still shows one, never "0 frames/s".
    FrameRateCounter slow(4.0);
    slow.shown(1.0);
    EXPECT_DOUBLE_EQ(slow.rate(2.0), 0.25);
    EXPECT_EQ(slow.label(2.0), "1 frame/s");
}

}  // namespace
}  // namespace volvis::viewer
