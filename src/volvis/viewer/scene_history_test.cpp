#include "volvis/viewer/scene_history.h"

#include <gtest/gtest.h>

namespace volvis::viewer {
namespace {

Scene with_zoom(float zoom) {
    Scene scene;
    scene.view.zoom = zoom;
    return scene;
}

TEST(SceneHistory, UndoAndRedoStepThroughChanges) {
    SceneHistory history;
    history.reset(with_zoom(1.f));
    EXPECT_FALSE(history.can_undo());
    history.record(with_zoom(2.f), false);
    history.record(with_zoom(2.f), false);  // unchanged: no step
    history.record(with_zoom(3.f), false);
    EXPECT_EQ(history.undo(), with_zoom(2.f));
    EXPECT_EQ(history.undo(), with_zoom(1.f));
    EXPECT_EQ(history.undo(), std::nullopt);
    EXPECT_EQ(history.redo(), with_zoom(2.f));
    EXPECT_EQ(history.redo(), with_zoom(3.f));
    EXPECT_EQ(history.redo(), std::nullopt);
}

TEST(SceneHistory, AGestureIsOneStep) {
    SceneHistory history;
    history.reset(with_zoom(1.f));
    // A drag: many changes while the mouse is held, then the release.
    for (float z = 1.1f; z < 2.f; z += 0.1f) history.record(with_zoom(z), true);
    history.record(with_zoom(2.f), true);
    history.record(with_zoom(2.f), false);
    // A second drag right after is a step of its own.
    history.record(with_zoom(2.5f), true);
    history.record(with_zoom(3.f), true);
    history.record(with_zoom(3.f), false);
    EXPECT_EQ(history.undo(), with_zoom(2.f));
    EXPECT_EQ(history.undo(), with_zoom(1.f));
    EXPECT_FALSE(history.can_undo());
}

TEST(SceneHistory, AGestureEndsEvenWhenItsLastFrameChangesNothing) {
    SceneHistory history;
    history.reset(with_zoom(1.f));
    history.record(with_zoom(2.f), true);
    history.record(with_zoom(2.f), false);  // released without moving further
    history.record(with_zoom(3.f), true);   // the next gesture
    EXPECT_EQ(history.undo(), with_zoom(2.f));
}

TEST(SceneHistory, ANewChangeDropsTheStepsUndone) {
    SceneHistory history;
    history.reset(with_zoom(1.f));
    history.record(with_zoom(2.f), false);
    history.record(with_zoom(3.f), false);
    history.undo();
    history.record(with_zoom(5.f), false);
    EXPECT_FALSE(history.can_redo());
    EXPECT_EQ(history.undo(), with_zoom(2.f));
    EXPECT_EQ(history.undo(), with_zoom(1.f));
}

TEST(SceneHistory, AnUndoneSceneReportedBackIsNoNewStep) {
    // The viewer installs the scene undo returns and reports it the next frame.
    SceneHistory history;
    history.reset(with_zoom(1.f));
    history.record(with_zoom(2.f), false);
    Scene back = *history.undo();
    history.record(back, false);
    EXPECT_TRUE(history.can_redo());
    EXPECT_EQ(history.redo(), with_zoom(2.f));
}

TEST(SceneHistory, ResetForgetsEverything) {
    SceneHistory history;
    history.reset(with_zoom(1.f));
    history.record(with_zoom(2.f), false);
    history.undo();
    history.reset(with_zoom(4.f));
    EXPECT_FALSE(history.can_undo());
    EXPECT_FALSE(history.can_redo());
}

TEST(SceneHistory, KeepsAtMostTheNewestSteps) {
    SceneHistory history;
    history.reset(with_zoom(1.f));
    int steps = int(SceneHistory::kMaxSteps) + 10;
    for (int i = 1; i <= steps; ++i) history.record(with_zoom(1.f + float(i)), false);
    int undone = 0;
    std::optional<Scene> last;
    while (std::optional<Scene> s = history.undo()) last = s, ++undone;
    EXPECT_EQ(undone, int(SceneHistory::kMaxSteps));
    EXPECT_EQ(last, with_zoom(1.f + float(steps - int(SceneHistory::kMaxSteps))));
}

}  // namespace
}  // namespace volvis::viewer
