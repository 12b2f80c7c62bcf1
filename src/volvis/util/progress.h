// Progress of long jobs (reading and writing volumes of gigabytes), and the bar that
// `volvis` draws for them on a terminal.
//
// The library prints nothing by itself: readers and writers count their bytes with a
// Progress, which tells the reporter installed by whoever runs them (the command
// installs a TerminalProgressBar when stderr is a terminal), and nothing when none is.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace volvis {

// Receives how far a job has got. Called on the thread that runs the job.
class ProgressReporter {
  public:
    virtual ~ProgressReporter() = default;
    // `done` of `total` bytes of the job `label` ("reading", "writing"); done rises.
    virtual void update(std::string_view label, std::uint64_t done,
                        std::uint64_t total) = 0;
    // The job ended, complete or not.
    virtual void finish() = 0;
};

// Installs `reporter` (which must outlive the object) as the one every Progress tells,
// for the lifetime of the object; the one installed before comes back afterwards.
class ScopedProgressReporter {
  public:
    explicit ScopedProgressReporter(ProgressReporter* reporter);
    ~ScopedProgressReporter();
    ScopedProgressReporter(const ScopedProgressReporter&) = delete;
    ScopedProgressReporter& operator=(const ScopedProgressReporter&) = delete;

  private:
    ProgressReporter* previous_;
};

// One job of `total` bytes, counted by whoever does it. A Progress made while another is
// alive belongs to that outer job (a slice of a stack, the data file of a header) and
// reports nothing itself, so the outer job's bar runs once from 0 to 100%; so does one
// made on another thread meanwhile. Each Progress is used on the thread that made it.
class Progress {
  public:
    // Tells the reporter that the job starts (0 of `total` done).
    Progress(std::string_view label, std::uint64_t total);
    ~Progress();  // tells the reporter the job ended
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void advance(std::uint64_t bytes);

  private:
    ProgressReporter* reporter_;  // null if none is installed or an outer job reports
    std::string label_;
    std::uint64_t done_ = 0, total_;
};

// "reading  42%  812.3 MB/s  0:07 left": `done` of `total` bytes after `seconds`. The
// rate is in decimal megabytes; the time left assumes the rate so far holds.
std::string format_progress_line(std::string_view label, std::uint64_t done,
                                 std::uint64_t total, double seconds);
// Seconds as "m:ss", or "h:mm:ss" from an hour on.
std::string format_duration(double seconds);

// Draws format_progress_line() in place (carriage return, no newline) through `write`,
// once a job has run for kDelay seconds and then at most every kInterval seconds, and
// erases the line when the job ends; a job that ends sooner draws nothing. `now` gives
// seconds from any fixed origin (a fake clock in tests).
class TerminalProgressBar : public ProgressReporter {
  public:
    static constexpr double kDelay = 0.5, kInterval = 0.1;

    TerminalProgressBar(std::function<void(std::string_view)> write,
                        std::function<double()> now);
    void update(std::string_view label, std::uint64_t done, std::uint64_t total) override;
    void finish() override;

  private:
    std::function<void(std::string_view)> write_;
    std::function<double()> now_;
    bool started_ = false, drawn_ = false;
    double start_ = 0, last_draw_ = 0;
    std::size_t width_ = 0;  // of the line drawn last, to erase it
};

// A TerminalProgressBar on `stream` with the steady clock if `stream` is a terminal,
// else null: pipes, files and tests see nothing.
std::unique_ptr<ProgressReporter> terminal_progress_bar(std::FILE* stream);

}  // namespace volvis
