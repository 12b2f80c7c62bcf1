#include "volvis/transfer/transfer_function_2d.h"

#include <gtest/gtest.h>

#include <cmath>

#include "volvis/util/error.h"

namespace volvis {
namespace {

// Apex at value 100; half-width 20 at the volume's largest gradient, 50.
constexpr float kMaxGradient = 50.f;
TriangleWidget widget() {
    TriangleWidget w;
    w.base = 100.f;
    w.radius = 20.f;
    w.opacity = 0.8f;
    return w;
}

TEST(TriangleWidget, OpacityFallsLinearlyFromTheApexLine) {
    TriangleWidget w = widget();
    EXPECT_FLOAT_EQ(w.opacity_at(100.f, 50.f, kMaxGradient), 0.8f);
    EXPECT_FLOAT_EQ(w.opacity_at(100.f, 10.f, kMaxGradient), 0.8f);
    EXPECT_FLOAT_EQ(w.opacity_at(110.f, 50.f, kMaxGradient), 0.4f);
    EXPECT_FLOAT_EQ(w.opacity_at(90.f, 50.f, kMaxGradient), 0.4f);
    EXPECT_FLOAT_EQ(w.opacity_at(115.f, 50.f, kMaxGradient), 0.2f);
    EXPECT_EQ(w.opacity_at(120.f, 50.f, kMaxGradient), 0.f);  // on the side
    EXPECT_EQ(w.opacity_at(80.f, 50.f, kMaxGradient), 0.f);
    EXPECT_EQ(w.opacity_at(130.f, 50.f, kMaxGradient), 0.f);  // outside
}

TEST(TriangleWidget, WidthScalesWithGradient) {
    TriangleWidget w = widget();
    // At half the largest gradient the half-width is 10.
    EXPECT_FLOAT_EQ(w.opacity_at(105.f, 25.f, kMaxGradient), 0.4f);
    EXPECT_EQ(w.opacity_at(110.f, 25.f, kMaxGradient), 0.f);
    // The same point at twice the largest gradient of another volume: half-width 40.
    EXPECT_FLOAT_EQ(w.opacity_at(110.f, 50.f, 25.f), 0.6f);
    // Zero gradient: only the apex itself; also for a constant volume (largest gradient
    // 0).
    EXPECT_FLOAT_EQ(w.opacity_at(100.f, 0.f, kMaxGradient), 0.8f);
    EXPECT_EQ(w.opacity_at(100.5f, 0.f, kMaxGradient), 0.f);
    EXPECT_FLOAT_EQ(w.opacity_at(100.f, 0.f, 0.f), 0.8f);
    EXPECT_EQ(w.opacity_at(101.f, 0.f, 0.f), 0.f);
}

TEST(TriangleWidget, ZeroOutsideTheGradientRange) {
    TriangleWidget w = widget();
    w.gradient_min = 10.f;
    w.gradient_max = 40.f;
    EXPECT_EQ(w.opacity_at(100.f, 5.f, kMaxGradient), 0.f);
    EXPECT_EQ(w.opacity_at(100.f, 45.f, kMaxGradient), 0.f);
    EXPECT_FLOAT_EQ(w.opacity_at(100.f, 10.f, kMaxGradient), 0.8f);
    EXPECT_FLOAT_EQ(w.opacity_at(100.f, 40.f, kMaxGradient), 0.8f);
    EXPECT_EQ(w.opacity_at(100.f, std::nanf(""), kMaxGradient), 0.f);
}

TEST(TransferFunction2D, OverlappingWidgetsCombineAsLayers) {
    TriangleWidget red = widget(), blue = widget();
    red.color = {1.f, 0.f, 0.f};
    red.opacity = 0.6f;
    blue.color = {0.f, 0.f, 1.f};
    blue.opacity = 0.2f;
    TransferFunction2D tf({red, blue});
    // Both on their apex: a = 1 - 0.4 * 0.8; colour weighted 0.6 : 0.2.
    Rgba c = tf.evaluate(100.f, 50.f, kMaxGradient);
    EXPECT_FLOAT_EQ(c.a, 0.68f);
    EXPECT_FLOAT_EQ(c.r, 0.75f);
    EXPECT_FLOAT_EQ(c.g, 0.f);
    EXPECT_FLOAT_EQ(c.b, 0.25f);
    // Moved apart, a point under one widget gets that widget alone.
    blue.base = 200.f;
    TransferFunction2D apart({red, blue});
    Rgba alone = apart.evaluate(200.f, 50.f, kMaxGradient);
    EXPECT_EQ(alone.rgb(), (Rgb{0.f, 0.f, 1.f}));
    EXPECT_FLOAT_EQ(alone.a, 0.2f);
    EXPECT_EQ(apart.evaluate(150.f, 50.f, kMaxGradient), (Rgba{}));  // neither
    EXPECT_EQ(TransferFunction2D().evaluate(100.f, 50.f, kMaxGradient), (Rgba{}));
}

TEST(TransferFunction2D, Validates) {
    auto with = [](auto change) {
        TriangleWidget w = widget();
        change(w);
        return std::vector<TriangleWidget>{w};
    };
    EXPECT_NO_THROW(TransferFunction2D(std::vector<TriangleWidget>{}));
    EXPECT_NO_THROW(TransferFunction2D(with([](TriangleWidget&) {})));
    EXPECT_THROW(TransferFunction2D(with([](TriangleWidget& w) { w.radius = 0.f; })),
                 Error);
    EXPECT_THROW(TransferFunction2D(with([](TriangleWidget& w) { w.radius = -1.f; })),
                 Error);
    EXPECT_THROW(
        TransferFunction2D(with([](TriangleWidget& w) { w.base = std::nanf(""); })),
        Error);
    EXPECT_THROW(
        TransferFunction2D(with([](TriangleWidget& w) { w.gradient_min = -1.f; })),
        Error);
    EXPECT_THROW(TransferFunction2D(with([](TriangleWidget& w) {
                     w.gradient_min = 5.f;
                     w.gradient_max = 4.f;
                 })),
                 Error);
    EXPECT_THROW(TransferFunction2D(with([](TriangleWidget& w) { w.opacity = 1.5f; })),
                 Error);
    EXPECT_THROW(TransferFunction2D(with([](TriangleWidget& w) { w.color.g = -0.1f; })),
                 Error);
}

}  // namespace
}  // namespace volvis
