#include "volvis/util/thread_pool.h"

#include <algorithm>

namespace volvis {

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::run(int threads, const std::function<void(int)>& job) {
    if (threads <= 1) return job(0);
    if (busy_.exchange(true)) {
        std::vector<std::thread> own;
        for (int i = 1; i < threads; ++i) own.emplace_back(job, i);
        job(0);
        for (std::thread& t : own) t.join();
        return;
    }
    {
        std::lock_guard lock(mutex_);
        while (int(workers_.size()) < threads - 1)
            workers_.emplace_back(&ThreadPool::work, this, int(workers_.size()) + 1);
        job_ = &job;
        participants_ = threads;
        running_ = threads - 1;
        ++generation_;
    }
    wake_.notify_all();
    job(0);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return running_ == 0; });
    job_ = nullptr;
    busy_ = false;
}

void ThreadPool::work(int index) {
    std::uint64_t seen = 0;
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        if (index >= participants_) continue;
        const std::function<void(int)>& job = *job_;
        lock.unlock();
        job(index);
        lock.lock();
        if (--running_ == 0) done_.notify_one();
    }
}

ThreadPool& ThreadPool::shared() {
    static ThreadPool pool;
    return pool;
}

int default_thread_count() {
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

void parallel_ranges(int count, const std::function<void(int begin, int end)>& body) {
    const int threads = std::clamp(count, 1, default_thread_count());
    ThreadPool::shared().run(threads, [&](int t) {
        body(int(std::int64_t(count) * t / threads),
             int(std::int64_t(count) * (t + 1) / threads));
    });
}

}  // namespace volvis
