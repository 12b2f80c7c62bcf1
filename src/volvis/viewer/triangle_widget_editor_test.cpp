#include "volvis/viewer/triangle_widget_editor.h"

#include <gtest/gtest.h>

namespace volvis::viewer {
namespace {

TransferFunction2D one_widget() {
    TriangleWidget w;
    w.base = 100.f;
    w.radius = 20.f;
    return TransferFunction2D({w});
}

const ValueRange kRange{0.f, 200.f};
const float kMaxGradient = 50.f;
const Tf2dTolerance kTolerance{3.f, 2.f};

TEST(TriangleWidgetEditor, ApexHandleMovesTheBase) {
    TransferFunction2D tf = one_widget();
    TriangleWidgetEditor editor(kRange, kMaxGradient);
    ASSERT_TRUE(editor.press(tf, {101.f, 1.f}, kTolerance));
    EXPECT_EQ(editor.grabbed(), TriangleWidgetEditor::Handle::Apex);
    editor.drag(tf, {150.f, 30.f});
    EXPECT_EQ(tf.widgets()[0].base, 150.f);
    EXPECT_EQ(tf.widgets()[0].radius, 20.f);
    editor.drag(tf, {900.f, 0.f});
    EXPECT_EQ(tf.widgets()[0].base, 200.f);  // kept within the range
}

TEST(TriangleWidgetEditor, RadiusHandleSetsTheRadius) {
    TransferFunction2D tf = one_widget();
    TriangleWidgetEditor editor(kRange, kMaxGradient);
    ASSERT_TRUE(editor.press(tf, {120.f, 49.f}, kTolerance));
    EXPECT_EQ(editor.grabbed(), TriangleWidgetEditor::Handle::Radius);
    editor.drag(tf, {140.f, 40.f});
    EXPECT_EQ(tf.widgets()[0].radius, 40.f);
    EXPECT_EQ(tf.widgets()[0].base, 100.f);
    editor.drag(tf, {90.f, 40.f});  // across the apex: the width is what counts
    EXPECT_EQ(tf.widgets()[0].radius, 10.f);
    editor.drag(tf, {100.f, 40.f});
    EXPECT_GT(tf.widgets()[0].radius, 0.f);
}

TEST(TriangleWidgetEditor, PressInsideTheTriangleDragsItByItsBase) {
    TransferFunction2D tf = one_widget();
    TriangleWidgetEditor editor(kRange, kMaxGradient);
    // Half way up the triangle is 10 wide on each side of the base.
    ASSERT_TRUE(editor.press(tf, {108.f, 25.f}, kTolerance));
    EXPECT_EQ(editor.grabbed(), TriangleWidgetEditor::Handle::Body);
    editor.drag(tf, {118.f, 25.f});
    EXPECT_EQ(tf.widgets()[0].base, 110.f);
    editor.release();
    EXPECT_FALSE(editor.press(tf, {140.f, 25.f}, kTolerance));  // outside
}

TEST(TriangleWidgetEditor, AddAndRemoveWidgets) {
    TransferFunction2D tf = one_widget();
    TriangleWidgetEditor editor(kRange, kMaxGradient);
    editor.add(tf, 30.f);
    ASSERT_EQ(tf.widgets().size(), 2u);
    EXPECT_EQ(editor.selected(), 1);
    EXPECT_EQ(tf.widgets()[1].base, 30.f);
    EXPECT_EQ(tf.widgets()[1].radius, 20.f);  // a tenth of the range
    editor.select(0);
    editor.remove_selected(tf);
    ASSERT_EQ(tf.widgets().size(), 1u);
    EXPECT_EQ(tf.widgets()[0].base, 30.f);
    EXPECT_FALSE(editor.selected());
}

}  // namespace
}  // namespace volvis::viewer
