#include "volvis/util/progress.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

namespace volvis {
namespace {

TEST(Progress, LineShowsPercentRateAndTimeLeft) {
    // 250 MB of 1000 MB in 2 s: 125 MB/s, 750 MB to go take 6 s.
    EXPECT_EQ(format_progress_line("reading", 250'000'000, 1'000'000'000, 2.0),
              "reading   25%  125.0 MB/s  0:06 left");
    EXPECT_EQ(format_progress_line("writing", 1'000'000'000, 1'000'000'000, 4.0),
              "writing  100%  250.0 MB/s  0:00 left");
    // Nothing done yet: no rate, no estimate.
    EXPECT_EQ(format_progress_line("reading", 0, 100, 1.0),
              "reading    0%  0.0 MB/s  ? left");
}

TEST(Progress, DurationsAreMinutesAndSecondsOrHours) {
    EXPECT_EQ(format_duration(0), "0:00");
    EXPECT_EQ(format_duration(59.4), "0:59");
    EXPECT_EQ(format_duration(61), "1:01");
    EXPECT_EQ(format_duration(3599), "59:59");
    EXPECT_EQ(format_duration(3600 + 2 * 60 + 3), "1:02:03");
}

// Times are multiples of 1/16 s, exact in binary, so that no comparison with 0.5 s or
// 0.1 s rounds.
struct FakeTerminal {
    double now = 64.0;  // any origin
    std::vector<std::string> writes;
    TerminalProgressBar bar{[this](std::string_view s) { writes.emplace_back(s); },
                            [this] { return now; }};
};

TEST(Progress, BarWaitsHalfASecondThenRedrawsAtMostTenTimesASecond) {
    FakeTerminal t;
    t.bar.update("reading", 0, 1000);  // starts the clock
    t.now += 0.4375;
    t.bar.update("reading", 400, 1000);
    EXPECT_TRUE(t.writes.empty());  // a short job draws nothing
    t.now += 0.0625;
    t.bar.update("reading", 500, 1000);
    ASSERT_EQ(t.writes.size(), 1u);
    EXPECT_EQ(t.writes[0],
              std::string("\r").append(format_progress_line("reading", 500, 1000, 0.5)));
    t.now += 0.0625;
    t.bar.update("reading", 550, 1000);
    EXPECT_EQ(t.writes.size(), 1u);  // too soon after the last
    t.now += 0.0625;
    t.bar.update("reading", 600, 1000);
    EXPECT_EQ(t.writes.size(), 2u);
    t.bar.finish();
    ASSERT_EQ(t.writes.size(), 3u);
    std::size_t width = format_progress_line("reading", 600, 1000, 0.625).size();
    EXPECT_EQ(t.writes[2], std::string("\r").append(width, ' ').append("\r"));  // erased
}

TEST(Progress, ShortJobEndsWithoutAnyOutput) {
    FakeTerminal t;
    t.bar.update("reading", 0, 10);
    t.now += 0.375;
    t.bar.update("reading", 10, 10);
    t.bar.finish();
    EXPECT_TRUE(t.writes.empty());
}

// Records what a Progress reports.
struct Recorder : ProgressReporter {
    std::vector<std::uint64_t> done;
    int finished = 0;
    void update(std::string_view, std::uint64_t d, std::uint64_t) override {
        done.push_back(d);
    }
    void finish() override { ++finished; }
};

TEST(Progress, OnlyTheOutermostJobReportsAndNothingWithoutAReporter) {
    Recorder recorder;
    {
        Progress unreported("reading", 10);
        unreported.advance(5);  // no reporter installed: a no-op
    }
    {
        ScopedProgressReporter install(&recorder);
        Progress outer("reading", 100);
        outer.advance(40);
        {
            Progress inner("reading", 10);  // part of the outer job
            inner.advance(10);
        }
        outer.advance(100);  // clamped to the total
    }
    EXPECT_EQ(recorder.done, (std::vector<std::uint64_t>{0, 40, 100}));
    EXPECT_EQ(recorder.finished, 1);
    Progress after("reading", 10);  // the reporter is uninstalled again
    after.advance(10);
    EXPECT_EQ(recorder.done.size(), 3u);
}

TEST(Progress, TerminalBarOnlyForATerminal) {
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    std::FILE* pipe_end = fdopen(pipe_fds[1], "w");
    EXPECT_EQ(terminal_progress_bar(pipe_end), nullptr);
    std::fclose(pipe_end);
    close(pipe_fds[0]);

    int master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0) GTEST_SKIP() << "no pseudo-terminal";
    ASSERT_EQ(grantpt(master), 0);
    ASSERT_EQ(unlockpt(master), 0);
    std::FILE* terminal = std::fopen(ptsname(master), "w");
    ASSERT_NE(terminal, nullptr);
    EXPECT_NE(terminal_progress_bar(terminal), nullptr);
    std::fclose(terminal);
    close(master);
}

}  // namespace
}  // namespace volvis
