#include "volvis/viewer/render_worker.h"

#include <exception>

namespace volvis::viewer {

RenderWorker::RenderWorker(int threads, std::function<void()> on_finished)
    : threads_(threads),
      on_finished_(std::move(on_finished)),
      thread_([this] { run(); }) {}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
        cancel_ = true;
    }
    wake_.notify_one();
    thread_.join();
}

void RenderWorker::submit(RenderJob job) {
    {
        std::lock_guard lock(mutex_);
        // A frame in flight at the new job's level or a coarser one finishes: while the
        // user drags, cancelling each coarse frame for the next would leave none to show.
        // A finer one (a refinement the change makes stale) is dropped.
        if (running_ && running_level_ > job.level) cancel_ = true;
        pending_ = std::move(job);
    }
    wake_.notify_one();
}

std::optional<RenderResult> RenderWorker::take_result() {
    std::lock_guard lock(mutex_);
    std::optional<RenderResult> result = std::move(result_);
    result_.reset();
    return result;
}

bool RenderWorker::busy() const {
    std::lock_guard lock(mutex_);
    return running_ || pending_.has_value();
}

std::optional<std::uint64_t> RenderWorker::in_flight() const {
    std::lock_guard lock(mutex_);
    if (!running_) return std::nullopt;
    return running_generation_;
}

void RenderWorker::run() {
    std::unique_lock lock(mutex_);
    while (true) {
        wake_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
        if (stopping_) return;
        RenderJob job = std::move(*pending_);
        pending_.reset();
        running_ = true;
        running_level_ = job.level;
        running_generation_ = job.generation;
        cancel_ = false;
        lock.unlock();

        RenderOptions options;
        options.threads = threads_;
        options.cancel = &cancel_;
        RenderResult result;
        result.generation = job.generation;
        result.level = job.level;
        if (job.scene.mode == RenderMode::PathTrace) {
            if (accumulated_generation_ != job.generation ||
                accumulated_level_ != job.level)
                accumulation_ = {};
            accumulated_generation_ = job.generation, accumulated_level_ = job.level;
            options.samples = 1;
            options.accumulation = &accumulation_;
        }
        try {
            result.image = job.frames->render(job.scene, options, &result.stats);
        } catch (const std::exception& e) {
            result.error = e.what();
        }
        if (options.accumulation) result.samples = accumulation_.samples;

        lock.lock();
        running_ = false;
        bool finished = !result.stats.cancelled;
        if (finished) result_ = std::move(result);
        if (finished && on_finished_) {
            lock.unlock();
            on_finished_();
            lock.lock();
        }
    }
}

}  // namespace volvis::viewer
