#include "volvis/viewer/refinement_scheduler.h"

#include <gtest/gtest.h>

namespace volvis::viewer {
namespace {

RefinementScheduler::Settings three_levels() {
    RefinementScheduler::Settings settings;
    settings.levels = {{0.25f, 2.f}, {0.5f, 1.f}, {1.f, 1.f}};
    settings.frame_budget_ms = 30.0;
    settings.settle_seconds = 0.1;
    return settings;
}

TEST(RefinementScheduler, RefinesLevelByLevelOnceInputStops) {
    RefinementScheduler scheduler(three_levels());
    scheduler.changed(0.0, false);
    EXPECT_EQ(scheduler.next(0.0), 0);  // nothing measured yet: coarsest first
    scheduler.rendered(scheduler.generation(), 0, 1.0);
    EXPECT_EQ(scheduler.next(0.01), 1);
    scheduler.rendered(scheduler.generation(), 1, 4.0);
    EXPECT_EQ(scheduler.next(0.02), 2);
    EXPECT_FALSE(scheduler.refined());
    scheduler.rendered(scheduler.generation(), 2, 16.0);
    EXPECT_TRUE(scheduler.refined());
    EXPECT_EQ(scheduler.next(0.03), std::nullopt);
}

TEST(RefinementScheduler, StaysCoarseWhileInputContinues) {
    RefinementScheduler scheduler(three_levels());
    // Full quality takes 100 ms: only the quarter-cost level (25 ms) fits 30 ms.
    scheduler.rendered(0, 2, 100.0);
    EXPECT_EQ(scheduler.interactive_level(), 1);
    scheduler.changed(1.0, true);
    EXPECT_EQ(scheduler.next(1.0), 1);
    scheduler.rendered(scheduler.generation(), 1, 25.0);
    EXPECT_EQ(scheduler.next(1.05), std::nullopt);  // input still going: wait for more
    EXPECT_EQ(scheduler.next(1.2), 2);              // settled: refine
}

TEST(RefinementScheduler, SlowFramesMakeTheInteractiveLevelCoarser) {
    RefinementScheduler scheduler(three_levels());
    scheduler.rendered(0, 1, 60.0);  // half resolution is already too slow
    EXPECT_EQ(scheduler.interactive_level(), 0);
    // 2 ms at 1/32 of the cost: half resolution (16 ms) fits, full (64 ms) does not.
    scheduler.rendered(0, 0, 2.0);
    EXPECT_EQ(scheduler.interactive_level(), 1);
    scheduler.rendered(0, 0, 0.5);
    EXPECT_EQ(scheduler.interactive_level(), 2);
}

TEST(RefinementScheduler, AChangeRestartsTheRefinementAndStaleFramesDoNotCount) {
    RefinementScheduler scheduler(three_levels());
    scheduler.changed(0.0, false);
    std::uint64_t old = scheduler.generation();
    scheduler.changed(0.0, false);
    scheduler.rendered(old, 2, 1.0);
    EXPECT_FALSE(scheduler.refined());
    EXPECT_EQ(scheduler.next(0.0), 2);  // the stale frame still measured the cost
}

TEST(RefinementScheduler, SceneAtQualityScalesTheImageAndTheStep) {
    Scene scene;
    scene.image.width = 400;
    scene.image.height = 3;
    scene.sampling.step = 0.5f;
    Scene coarse = scene_at_quality(scene, {0.25f, 3.f});
    EXPECT_EQ(coarse.image.width, 100);
    EXPECT_EQ(coarse.image.height, 1);
    EXPECT_FLOAT_EQ(coarse.sampling.step, 1.5f);
    scene.sampling.step = 60.f;
    EXPECT_EQ(scene_at_quality(scene, {1.f, 2.f}).sampling.step, 100.f);
}

}  // namespace
}  // namespace volvis::viewer
