#include "volvis/viewer/axis_ticks.h"

#include <gtest/gtest.h>

namespace volvis::viewer {
namespace {

TEST(AxisTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
    // The CT head's range: about 3365 over 6 ticks is 673, nearest nice 500.
    AxisTicks ct = nice_ticks(-1117.f, 2248.f, 6);
    EXPECT_FLOAT_EQ(ct.step, 500.f);
    EXPECT_EQ(ct.values,
              (std::vector<float>{-1000.f, -500.f, 0.f, 500.f, 1000.f, 1500.f, 2000.f}));
    EXPECT_FLOAT_EQ(nice_ticks(0.f, 1.f, 5).step, 0.2f);    // 0.25 -> 0.2
    EXPECT_FLOAT_EQ(nice_ticks(0.f, 255.f, 6).step, 50.f);  // 51 -> 50
    EXPECT_FLOAT_EQ(nice_ticks(0.f, 100.f, 4).step, 20.f);  // 33.3 -> 20
    EXPECT_FLOAT_EQ(nice_ticks(0.f, 100.f, 3).step, 50.f);  // 50
    EXPECT_FLOAT_EQ(nice_ticks(0.f, 0.003f, 4).step, 0.001f);
}

TEST(AxisTicks, TicksLieWithinTheIntervalIncludingItsEnds) {
    AxisTicks unit = nice_ticks(0.f, 1.f, 6);
    ASSERT_EQ(unit.values.size(), 6u);
    EXPECT_FLOAT_EQ(unit.values.front(), 0.f);
    EXPECT_FLOAT_EQ(unit.values.back(), 1.f);
    for (float lo : {-3.7f, 0.1f, 12.5f}) {
        AxisTicks t = nice_ticks(lo, lo + 7.3f, 5);
        ASSERT_GE(t.values.size(), 3u);
        for (float v : t.values) {
            EXPECT_GE(v, lo);
            EXPECT_LE(v, lo + 7.3f);
        }
    }
}

TEST(AxisTicks, AnEmptyIntervalHasNoTicks) {
    EXPECT_TRUE(nice_ticks(1.f, 1.f, 5).values.empty());
    EXPECT_TRUE(nice_ticks(2.f, 1.f, 5).values.empty());
}

TEST(AxisTicks, LabelsShowTheDecimalsTheStepNeeds) {
    EXPECT_EQ(tick_label(1500.f, 500.f), "1500");
    EXPECT_EQ(tick_label(0.4f, 0.2f), "0.4");
    EXPECT_EQ(tick_label(0.25f, 0.05f), "0.25");
    EXPECT_EQ(tick_label(-1e-8f, 0.2f), "0");
    EXPECT_EQ(tick_label(-0.5f, 0.5f), "-0.5");
}

}  // namespace
}  // namespace volvis::viewer
