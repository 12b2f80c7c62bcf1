// RenderWorker: runs render() on its own thread so that the user interface never waits for
// a frame. A new job waits for the frame in flight if that is as coarse as the new one or
// coarser, and cancels it (RenderOptions::cancel) if it is finer; a newer job replaces
// the one waiting. Only the newest finished, uncancelled frame is handed back. Path
// tracing takes one sample per pixel a frame, added to those of the frames before of
// the same generation and level (RenderOptions::accumulation): submitting a job again
// refines its image.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "volvis/render/image.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/scene.h"

namespace volvis::viewer {

struct RenderJob {
    // The volume and what its frames reuse: the worker's thread is the only one that
    // renders with it.
    std::shared_ptr<FrameCache> frames;
    Scene scene;
    std::uint64_t generation = 0;  // the caller's version of the scene
    int level = 0;                 // the caller's quality level, higher is finer
};

struct RenderResult {
    Image image;
    RenderStats stats;
    std::uint64_t generation = 0;
    int level = 0;
    int samples = 0;    // path tracing: the samples per pixel the image is the mean of
    std::string error;  // set, with an empty image, if render() threw
};

class RenderWorker {
  public:
    // `threads` as in RenderOptions; `on_finished` is called on the worker thread after
    // each frame that completes (e.g. to wake the user interface's event loop).
    explicit RenderWorker(int threads = 0, std::function<void()> on_finished = {});
    ~RenderWorker();  // cancels the frame in flight and joins
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    // Replaces the job waiting, if any, and cancels the one in flight if it is finer.
    void submit(RenderJob job);
    // The newest frame finished since the last call, if any.
    std::optional<RenderResult> take_result();
    // True while a job waits or runs.
    bool busy() const;
    // The generation of the job in flight, if one is.
    std::optional<std::uint64_t> in_flight() const;

  private:
    void run();

    int threads_;
    std::function<void()> on_finished_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<RenderJob> pending_;
    std::optional<RenderResult> result_;
    bool running_ = false, stopping_ = false;
    int running_level_ = 0;                 // the level of the job in flight
    std::uint64_t running_generation_ = 0;  // and its generation
    std::atomic<bool> cancel_{false};
    // Path tracing: the samples so far of the generation and level of the last frame.
    SampleAccumulation accumulation_;
    std::uint64_t accumulated_generation_ = 0;
    int accumulated_level_ = 0;
    std::thread thread_;  // last: starts after everything it uses exists
};

}  // namespace volvis::viewer
