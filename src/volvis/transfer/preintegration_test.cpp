// The pre-integration table against integrals worked out by hand.
#include "volvis/transfer/preintegration.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volvis {
namespace {

constexpr int kLast = PreintegrationTable::kSize - 1;

// The value of entry i of a table over [lo, hi].
float entry_value(float lo, float hi, int i) { return lo + (hi - lo) * float(i) / kLast; }

TEST(Preintegration, ConstantFunctionGivesTheCorrectedSampleOpacity) {
    const Rgba c{0.2f, 0.4f, 0.6f, 0.3f};
    const TransferFunction1D tf({{0.f, c}, {100.f, c}});
    for (float step : {0.1f, 1.f, 2.5f}) {
        const PreintegrationTable table(tf, 0.f, 100.f, step);
        for (auto [front, back] :
             {std::pair{0, 0}, {0, kLast}, {200, 17}, {kLast, 128}}) {
            const Rgba& e = table.entry(front, back);
            EXPECT_NEAR(e.a, 1.f - std::pow(0.7f, step), 1e-5f) << front << " " << back;
            EXPECT_NEAR(e.r, c.r, 1e-5f);
            EXPECT_NEAR(e.g, c.g, 1e-5f);
            EXPECT_NEAR(e.b, c.b, 1e-5f);
        }
    }
}

// Opacity rising linearly, a(s) = c s: the extinction -ln(1 - c s) has the integral
// F(s) = ((1 - c s) ln(1 - c s) + c s) / c, and a segment from sf to sb of length d
// has opacity 1 - exp(-d (F(sb) - F(sf)) / (sb - sf)).
TEST(Preintegration, RampMatchesTheClosedFormIntegral) {
    const float hi = 200.f, top = 0.8f, c = top / hi;
    const TransferFunction1D tf(
        {{0.f, {1.f, 1.f, 1.f, 0.f}}, {hi, {1.f, 1.f, 1.f, top}}});
    auto integral = [c](double s) {
        const double u = 1.0 - c * s;
        return (u * std::log(u) + c * s) / c;
    };
    const float step = 1.5f;
    const PreintegrationTable table(tf, 0.f, hi, step);
    for (auto [front, back] : {std::pair{0, kLast}, {kLast, 0}, {10, 11}, {40, 200}}) {
        const double sf = entry_value(0.f, hi, front), sb = entry_value(0.f, hi, back);
        const double mean = (integral(sb) - integral(sf)) / (sb - sf);
        EXPECT_NEAR(table.entry(front, back).a, 1.0 - std::exp(-step * mean), 2e-4)
            << front << " " << back;
    }
}

// A spike of opacity between two neighbouring entries: no sample at an entry sees it,
// the segment across it does (what pre-integration is for).
TEST(Preintegration, SegmentSeesASpikeBetweenItsEnds) {
    const TransferFunction1D tf({{0.f, {1.f, 0.f, 0.f, 0.f}},
                                 {50.1f, {1.f, 0.f, 0.f, 0.f}},
                                 {50.2f, {1.f, 0.f, 0.f, 1.f}},
                                 {50.3f, {1.f, 0.f, 0.f, 0.f}},
                                 {255.f, {1.f, 0.f, 0.f, 0.f}}});
    const PreintegrationTable table(tf, 0.f, 255.f, 1.f);
    EXPECT_EQ(table.entry(50, 50).a, 0.f);
    EXPECT_EQ(table.entry(51, 51).a, 0.f);
    EXPECT_GT(table.entry(50, 51).a, 0.f);
    EXPECT_GT(table.entry(51, 50).a, 0.f);
    EXPECT_EQ(table.entry(51, 60).a, 0.f);
    EXPECT_FLOAT_EQ(table.entry(50, 51).r, 1.f);
}

// Red below 99.5, blue above 100.5, constant opacity: a segment symmetric about 100
// averages them.
TEST(Preintegration, ColourIsTheMeanAlongTheSegment) {
    const Rgba red{1.f, 0.f, 0.f, 0.5f}, blue{0.f, 0.f, 1.f, 0.5f};
    const TransferFunction1D tf(
        {{0.f, red}, {99.5f, red}, {100.5f, blue}, {200.f, blue}});
    const PreintegrationTable table(tf, 0.f, 200.f, 1.f);
    for (int front : {0, 30, 100}) {
        const Rgba& e = table.entry(front, kLast - front);
        EXPECT_NEAR(e.r, 0.5f, 1e-4f) << front;
        EXPECT_NEAR(e.g, 0.f, 1e-6f);
        EXPECT_NEAR(e.b, 0.5f, 1e-4f);
        EXPECT_NEAR(e.a, 0.5f, 1e-5f);
    }
    EXPECT_NEAR(table.entry(0, 10).r, 1.f, 1e-6f);
    EXPECT_NEAR(table.entry(kLast, 200).b, 1.f, 1e-6f);
}

}  // namespace
}  // namespace volvis
