#include "volvis/viewer/refinement_scheduler.h"

#include <gtest/gtest.h>

#include <random>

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

TEST(RefinementScheduler, RendersTheFinestLevelUntilItsFramesAreDone) {
    RefinementScheduler scheduler(three_levels());
    Scene scene;
    scene.mode = RenderMode::PathTrace;
    scene.pathtrace.samples = 3;
    scheduler.changed(0.0, false, full_quality_frames(scene));
    for (int level : {0, 1}) scheduler.rendered(scheduler.generation(), level, 1.0);
    for (int frame = 0; frame < 3; ++frame) {
        EXPECT_FALSE(scheduler.refined());
        EXPECT_EQ(scheduler.full_frames(), frame);
        EXPECT_EQ(scheduler.next(1.0), 2);
        scheduler.rendered(scheduler.generation(), 2, 4.0);
    }
    EXPECT_TRUE(scheduler.refined());
    EXPECT_EQ(scheduler.next(1.0), std::nullopt);
    // A frame of an older scene adds nothing to the new one's.
    scheduler.changed(2.0, false, 2);
    scheduler.rendered(scheduler.generation() - 1, 2, 4.0);
    EXPECT_EQ(scheduler.full_frames(), 0);
    EXPECT_EQ(full_quality_frames(Scene{}), 1);  // compositing: one frame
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

TEST(RefinementScheduler, SustainedSlowOrFastFramesChangeTheInteractiveLevel) {
    RefinementScheduler scheduler(three_levels());
    // 2 ms at 1/32 of the cost: half resolution (16 ms) fits, full (64 ms) does not.
    scheduler.rendered(0, 0, 2.0);
    EXPECT_EQ(scheduler.interactive_level(), 1);
    // Half resolution now takes 60 ms, twice the budget: within a few frames the average
    // passes the hysteresis and the level turns coarser.
    int frames = 0;
    while (scheduler.interactive_level() == 1 && frames < 100)
        scheduler.rendered(0, 1, 60.0), ++frames;
    EXPECT_EQ(scheduler.interactive_level(), 0);
    EXPECT_LE(frames, 5);
    // The scene gets cheap (full quality 8 ms): it turns finer again, to full quality.
    frames = 0;
    while (scheduler.interactive_level() < 2 && frames < 100)
        scheduler.rendered(0, scheduler.interactive_level(), 8.0 / 32), ++frames;
    EXPECT_EQ(scheduler.interactive_level(), 2);
    EXPECT_LE(frames, 15);
}

TEST(RefinementScheduler, NoisyFrameTimesSwitchTheLevelAtMostTwice) {
    RefinementScheduler::Settings settings = three_levels();
    RefinementScheduler scheduler(settings);
    // Half resolution (a quarter of the cost) takes the whole budget on average: the
    // worst case, each frame's time alone falling on either side of the budget.
    const double full_ms = 4.0 * settings.frame_budget_ms;
    std::mt19937 random(7);
    std::uniform_real_distribution<double> noise(0.6, 1.4);
    int switches = 0, single_frame_switches = 0, single_frame_level = 0;
    int level = scheduler.interactive_level();
    for (int frame = 0; frame < 300; ++frame) {
        double ms = full_ms * settings.levels[level].cost() * noise(random);
        // What choosing from this frame's time alone would have done.
        double per_cost = ms / settings.levels[level].cost();
        int alone = per_cost * settings.levels[1].cost() <= settings.frame_budget_ms;
        scheduler.rendered(0, level, ms);
        switches += scheduler.interactive_level() != level;
        level = scheduler.interactive_level();
        single_frame_switches += alone != single_frame_level;
        single_frame_level = alone;
    }
    EXPECT_LE(switches, 2);
    EXPECT_GT(single_frame_switches, 50);  // the noise is enough to flicker
}

TEST(RefinementScheduler, TheCoarseVolumeHalvesTheCostOfALevel) {
    EXPECT_FLOAT_EQ((QualityLevel{0.5f, 1.f, 1}.cost()), 0.125f);
    EXPECT_FLOAT_EQ((QualityLevel{0.5f, 2.f, 0}.cost()), 0.125f);
    // The default levels: the drag's from the coarse volume, the last from the volume.
    const RefinementScheduler::Settings settings;
    for (int level = 0; level + 1 < int(settings.levels.size()); ++level)
        EXPECT_EQ(settings.levels[level].volume_level, 1) << level;
    EXPECT_EQ(settings.levels.back().volume_level, 0);
    EXPECT_EQ(settings.levels.back().cost(), 1.f);
}

TEST(RefinementScheduler, TheChoiceOfTheCoarseVolumeHasHysteresis) {
    // The default levels, with frame times around the budget at the finest coarse-volume
    // level, half resolution (1/8 of full quality's cost): full quality costs 8 budgets.
    const RefinementScheduler::Settings settings;
    RefinementScheduler scheduler(settings);
    const double full_ms = 8.0 * settings.frame_budget_ms;
    std::mt19937 random(11);
    std::uniform_real_distribution<double> noise(0.6, 1.4);
    int level = scheduler.interactive_level(), switches = 0;
    for (int frame = 0; frame < 300; ++frame) {
        scheduler.rendered(0, level,
                           full_ms * settings.levels[level].cost() * noise(random));
        switches += scheduler.interactive_level() != level;
        level = scheduler.interactive_level();
    }
    EXPECT_LE(switches, 2);
    // Frames from the coarse volume stay below full quality, whose frame takes 8 budgets.
    EXPECT_LT(level, scheduler.finest());
    // Once frames are fast enough for full quality (a quarter of the budget), it leaves
    // the coarse volume.
    int frames = 0;
    while (scheduler.interactive_level() < scheduler.finest() && frames < 100)
        scheduler.rendered(0, scheduler.interactive_level(),
                           0.25 * settings.frame_budget_ms *
                               settings.levels[scheduler.interactive_level()].cost()),
            ++frames;
    EXPECT_EQ(scheduler.interactive_level(), scheduler.finest());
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
