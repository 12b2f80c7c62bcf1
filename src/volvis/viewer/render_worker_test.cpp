#include "volvis/viewer/render_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "volvis/volume/phantoms.h"

namespace volvis::viewer {
namespace {

// Waits until the worker renders the job of `generation`.
void wait_until_in_flight(const RenderWorker& worker, std::uint64_t generation) {
    for (int i = 0; i < 5000 && worker.in_flight() != generation; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_EQ(worker.in_flight(), generation);
}

std::optional<RenderResult> wait_for_result(RenderWorker& worker) {
    for (int i = 0; i < 2000; ++i) {
        if (std::optional<RenderResult> result = worker.take_result()) return result;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
}

// The worker calls its callback after it hands a frame's result over, so a test that has
// taken the result waits for the callback before it counts.
void wait_for_callbacks(const std::atomic<int>& finished, int count) {
    for (int i = 0; i < 1000 && finished < count; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

Scene small_scene(int size) {
    Scene scene;
    scene.image.width = scene.image.height = size;
    return scene;
}

TEST(RenderWorker, RendersTheJobAsRenderDoes) {
    auto data =
        std::make_shared<FrameCache>(std::make_shared<const Volume>(make_sphere(16)));
    RenderWorker worker(1);
    worker.submit({data, small_scene(24), 7, 2});
    std::optional<RenderResult> result = wait_for_result(worker);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->generation, 7u);
    EXPECT_EQ(result->level, 2);
    Image expected = render(data->shared_volume(), small_scene(24));
    EXPECT_EQ(result->image.pixels(), expected.pixels());
    EXPECT_FALSE(worker.busy());
}

TEST(RenderWorker, PathTracingAddsASampleForEachJobOfTheSameGenerationAndLevel) {
    auto data =
        std::make_shared<FrameCache>(std::make_shared<const Volume>(make_sphere(16)));
    RenderWorker worker(2);
    Scene scene = small_scene(24);
    scene.mode = RenderMode::PathTrace;
    for (int samples = 1; samples <= 3; ++samples) {
        worker.submit({data, scene, 7, 2});
        std::optional<RenderResult> result = wait_for_result(worker);
        ASSERT_TRUE(result);
        EXPECT_EQ(result->samples, samples);
        Scene taken = scene;
        taken.pathtrace.samples = samples;
        EXPECT_EQ(result->image.pixels(), render(data->shared_volume(), taken).pixels());
    }
    // Another generation starts afresh.
    worker.submit({data, scene, 8, 2});
    std::optional<RenderResult> result = wait_for_result(worker);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->samples, 1);
}

TEST(RenderWorker, ACoarserJobCancelsTheFinerOneInFlight) {
    auto data =
        std::make_shared<FrameCache>(std::make_shared<const Volume>(make_sphere(96)));
    Scene slow = small_scene(1500);
    slow.sampling.step = 0.05f;
    slow.sampling.interpolation = Interpolation::Cubic;
    std::atomic<int> finished{0};
    RenderWorker worker(1, [&] { ++finished; });
    worker.submit({data, slow, 1, 3});
    wait_until_in_flight(worker, 1);
    auto start = std::chrono::steady_clock::now();
    worker.submit({data, small_scene(8), 2, 0});
    std::optional<RenderResult> result = wait_for_result(worker);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->generation, 2u);  // the slow frame was dropped, not shown
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
    wait_for_callbacks(finished, 1);
    EXPECT_EQ(finished, 1);
}

TEST(RenderWorker, AJobOfTheSameLevelWaitsForTheOneInFlight) {
    // While the user drags, every frame brings a new coarse job: each frame in flight
    // finishes, the newest job waiting renders next, and the ones between are skipped.
    auto data =
        std::make_shared<FrameCache>(std::make_shared<const Volume>(make_sphere(64)));
    // About 0.1 s (seconds under the sanitizers): long enough to be in flight while the
    // two jobs after it arrive.
    Scene slow = small_scene(400);
    slow.sampling.step = 0.1f;
    slow.sampling.interpolation = Interpolation::Cubic;
    std::atomic<int> finished{0};
    RenderWorker worker(1, [&] { ++finished; });
    worker.submit({data, slow, 1, 0});
    wait_until_in_flight(worker, 1);
    worker.submit({data, small_scene(8), 2, 0});
    worker.submit({data, small_scene(8), 3, 0});
    for (int i = 0; i < 12000 && worker.busy(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::optional<RenderResult> result = worker.take_result();
    ASSERT_TRUE(result);
    EXPECT_EQ(result->generation, 3u);
    wait_for_callbacks(finished, 2);
    EXPECT_EQ(finished, 2);  // generation 1 finished, 2 was replaced before it started
}

}  // namespace
}  // namespace volvis::viewer
