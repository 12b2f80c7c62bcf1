#include "volvis/viewer/control_point_editor.h"

#include <gtest/gtest.h>

namespace volvis::viewer {
namespace {

TransferFunction1D three_points() {
    return TransferFunction1D({{0.f, {0.f, 0.f, 0.f, 0.f}},
                               {50.f, {1.f, 0.f, 0.f, 0.5f}},
                               {100.f, {1.f, 1.f, 1.f, 1.f}}});
}

const TfTolerance kTolerance{2.f, 0.05f};

TEST(ControlPointEditor, PressOnEmptySpaceAddsAPointWithTheFunctionsColour) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    ASSERT_TRUE(editor.press(tf, {25.f, 0.8f}, kTolerance));
    ASSERT_EQ(tf.points().size(), 4u);
    EXPECT_EQ(editor.selected(), 1);
    const ControlPoint& added = tf.points()[1];
    EXPECT_EQ(added.value, 25.f);
    EXPECT_FLOAT_EQ(added.color.a, 0.8f);
    EXPECT_FLOAT_EQ(added.color.r, 0.5f);  // halfway from black to red
    EXPECT_TRUE(editor.dragging());
}

TEST(ControlPointEditor, PressNearAPointGrabsItInsteadOfAdding) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    ASSERT_TRUE(editor.press(tf, {51.f, 0.52f}, kTolerance));
    EXPECT_EQ(tf.points().size(), 3u);
    EXPECT_EQ(editor.selected(), 1);
}

TEST(ControlPointEditor, InnerPointsStayBetweenTheirNeighbours) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    editor.press(tf, {50.f, 0.5f}, kTolerance);
    editor.drag(tf, {70.f, 0.9f});
    EXPECT_EQ(tf.points()[1].value, 70.f);
    EXPECT_FLOAT_EQ(tf.points()[1].color.a, 0.9f);
    editor.drag(tf, {500.f, 2.f});
    EXPECT_LT(tf.points()[1].value, 100.f);
    EXPECT_GT(tf.points()[1].value, 99.f);
    EXPECT_EQ(tf.points()[1].color.a, 1.f);
    editor.drag(tf, {-500.f, -1.f});
    EXPECT_GT(tf.points()[1].value, 0.f);
    EXPECT_EQ(tf.points()[1].color.a, 0.f);
    EXPECT_EQ(tf.points().size(), 3u);
}

TEST(ControlPointEditor, EndPointsMoveOnlyVertically) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    editor.press(tf, {100.f, 1.f}, kTolerance);
    editor.drag(tf, {80.f, 0.25f});
    EXPECT_EQ(tf.points()[2].value, 100.f);
    EXPECT_FLOAT_EQ(tf.points()[2].color.a, 0.25f);
    editor.release();
    editor.press(tf, {0.f, 0.f}, kTolerance);
    editor.drag(tf, {30.f, 0.4f});
    EXPECT_EQ(tf.points()[0].value, 0.f);
    EXPECT_FLOAT_EQ(tf.points()[0].color.a, 0.4f);
}

TEST(ControlPointEditor, AfterReleaseDragsChangeNothing) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    editor.press(tf, {50.f, 0.5f}, kTolerance);
    editor.release();
    editor.drag(tf, {60.f, 0.1f});
    EXPECT_EQ(tf, three_points());
}

TEST(ControlPointEditor, RightPressDeletesInnerPointsButNotEndPoints) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    EXPECT_FALSE(editor.remove(tf, {0.f, 0.f}, kTolerance));
    EXPECT_FALSE(editor.remove(tf, {100.f, 1.f}, kTolerance));
    EXPECT_FALSE(editor.remove(tf, {30.f, 0.5f}, kTolerance));  // nothing there
    EXPECT_EQ(tf.points().size(), 3u);
    editor.select(2);
    EXPECT_TRUE(editor.remove(tf, {50.f, 0.5f}, kTolerance));
    ASSERT_EQ(tf.points().size(), 2u);
    EXPECT_EQ(tf.points()[1].value, 100.f);
    EXPECT_EQ(editor.selected(), 1);  // still the same point
}

TEST(ControlPointEditor, ColourPickerKeepsTheOpacity) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    editor.press(tf, {50.f, 0.5f}, kTolerance);
    editor.set_color(tf, {0.f, 0.f, 1.f});
    EXPECT_EQ(tf.points()[1].color, (Rgba{0.f, 0.f, 1.f, 0.5f}));
}

}  // namespace
}  // namespace volvis::viewer

namespace volvis::viewer {
namespace {

TEST(ControlPointEditor, TypedPositionsFollowTheRulesOfADrag) {
    TransferFunction1D tf = three_points();
    ControlPointEditor editor;
    editor.select(1);  // selected, not grabbed
    editor.move_selected(tf, {80.f, 0.25f});
    EXPECT_EQ(tf.points()[1].value, 80.f);
    EXPECT_FLOAT_EQ(tf.points()[1].color.a, 0.25f);
    editor.move_selected(tf, {500.f, 2.f});  // past the neighbour, above opacity 1
    EXPECT_LT(tf.points()[1].value, 100.f);
    EXPECT_GT(tf.points()[1].value, 99.99f);
    EXPECT_FLOAT_EQ(tf.points()[1].color.a, 1.f);
    editor.select(0);  // an end point keeps its value
    editor.move_selected(tf, {-40.f, 0.5f});
    EXPECT_EQ(tf.points()[0].value, 0.f);
    EXPECT_FLOAT_EQ(tf.points()[0].color.a, 0.5f);
}

}  // namespace
}  // namespace volvis::viewer
