#include "volvis/util/progress.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "volvis/util/error.h"

namespace volvis {

namespace {

// Atomic, as readers may run on several threads at once (the Python module's, say).
std::atomic<ProgressReporter*> installed_reporter = nullptr;
std::atomic<int> open_jobs = 0;  // Progress objects alive: only the first reports

}  // namespace

ScopedProgressReporter::ScopedProgressReporter(ProgressReporter* reporter)
    : previous_(installed_reporter) {
    installed_reporter = reporter;
}

ScopedProgressReporter::~ScopedProgressReporter() { installed_reporter = previous_; }

Progress::Progress(std::string_view label, std::uint64_t total)
    : reporter_(open_jobs.fetch_add(1) == 0 ? installed_reporter.load() : nullptr),
      label_(label),
      total_(total) {
    if (reporter_) reporter_->update(label_, 0, total_);  // the job's clock starts
}

Progress::~Progress() {
    --open_jobs;
    if (reporter_) reporter_->finish();
}

void Progress::advance(std::uint64_t bytes) {
    done_ = std::min(total_, done_ + bytes);
    if (reporter_) reporter_->update(label_, done_, total_);
}

std::string format_duration(double seconds) {
    auto s = std::int64_t(std::lround(std::max(0.0, seconds)));
    char text[32];
    if (s < 3600)
        std::snprintf(text, sizeof text, "%d:%02d", int(s / 60), int(s % 60));
    else
        std::snprintf(text, sizeof text, "%lld:%02d:%02d",
                      static_cast<long long>(s / 3600), int(s / 60 % 60), int(s % 60));
    return text;
}

std::string format_progress_line(std::string_view label, std::uint64_t done,
                                 std::uint64_t total, double seconds) {
    int percent = total > 0 ? int(done * 100 / total) : 100;
    double rate = seconds > 0 ? double(done) / seconds : 0.0;  // bytes per second
    char numbers[64];
    std::snprintf(numbers, sizeof numbers, "%3d%%  %.1f MB/s", percent, rate / 1e6);
    std::string left = rate > 0 ? format_duration(double(total - done) / rate) : "?";
    return str_cat(label, "  ", numbers, "  ", left, " left");
}

TerminalProgressBar::TerminalProgressBar(std::function<void(std::string_view)> write,
                                         std::function<double()> now)
    : write_(std::move(write)), now_(std::move(now)) {}

void TerminalProgressBar::update(std::string_view label, std::uint64_t done,
                                 std::uint64_t total) {
    double t = now_();
    if (!started_) {
        started_ = true;
        start_ = t;
    }
    if (t - start_ < kDelay || (drawn_ && t - last_draw_ < kInterval)) return;
    std::string line = format_progress_line(label, done, total, t - start_);
    // Pad over the end of a longer line drawn before.
    std::size_t width = line.size();
    line.resize(std::max(width, width_), ' ');
    write_(str_cat("\r", line));
    width_ = width;
    drawn_ = true;
    last_draw_ = t;
}

void TerminalProgressBar::finish() {
    if (drawn_) write_(std::string("\r").append(width_, ' ').append("\r"));
    started_ = drawn_ = false;
    width_ = 0;
}

std::unique_ptr<ProgressReporter> terminal_progress_bar(std::FILE* stream) {
    if (!isatty(fileno(stream))) return nullptr;
    auto write = [stream](std::string_view text) {
        std::fwrite(text.data(), 1, text.size(), stream);
        std::fflush(stream);
    };
    auto now = [] {
        using namespace std::chrono;
        return duration<double>(steady_clock::now().time_since_epoch()).count();
    };
    return std::make_unique<TerminalProgressBar>(write, now);
}

}  // namespace volvis
