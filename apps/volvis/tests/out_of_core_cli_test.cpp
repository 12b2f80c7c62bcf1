// `volvis render` of a volume four times larger than --max-memory: rendered out of core,
// with the image of the volume in memory and a peak resident memory within the budget
// plus a quarter (beyond what the program takes for a tiny volume).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <vector>

#include "test_support.h"
#include "volvis/util/error.h"

namespace volvis {
namespace {

using testing::ScratchDir;

// Runs volvis with `arguments` (no shell); its exit status and peak resident memory.
struct MeasuredRun {
    int status = -1;
    std::uint64_t peak_bytes = 0;
};
MeasuredRun run_measured(const std::vector<std::string>& arguments) {
    std::vector<char*> argv = {const_cast<char*>(VOLVIS_BINARY)};
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t child = ::fork();
    if (child == 0) {
        ::execv(VOLVIS_BINARY, argv.data());
        ::_exit(127);
    }
    int status = 0;
    rusage usage{};
    ::wait4(child, &status, 0, &usage);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1,
            std::uint64_t(usage.ru_maxrss) * 1024};
}

// An n^3 16-bit ball of falling density (500 MiB for 640^3), written raw slice by slice.
void write_ball(const std::string& path, int n) {
    std::ofstream out(path, std::ios::binary);
    std::vector<std::uint16_t> slice(std::size_t(n) * n);
    const float c = 0.5f * float(n);
    for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const float r =
                    std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
                slice[std::size_t(y) * n + x] =
                    std::uint16_t(std::clamp(4000.f - 7680.f / n * r, 0.f, 4000.f));
            }
        out.write(reinterpret_cast<const char*>(slice.data()),
                  std::streamsize(slice.size() * sizeof(std::uint16_t)));
    }
    ASSERT_TRUE(out.good());
}

TEST(OutOfCoreRender, StaysWithinItsBudgetAndGivesTheInMemoryImage) {
    ScratchDir dir;
    // Memory is not measured under the sanitizers, which hold their own: a smaller ball.
    const int n = testing::kAddressSanitizer ? 224 : 640;
    const std::uint64_t budget_mib = testing::kAddressSanitizer ? 5 : 128;
    const std::string budget_flag = str_cat(budget_mib, "M");
    const std::uint64_t budget = budget_mib << 20;
    const std::string volume = dir.file("ball.raw");
    write_ball(volume, n);
    const std::vector<std::string> common = {
        "render",     volume,    "--raw-dims",  str_cat(n, "x", n, "x", n),
        "--raw-type", "uint16",  "--mode",      "composite",
        "--tf",       "ct-bone", "--size",      "256",
        "--azimuth",  "30",      "--elevation", "20",
        "--threads",  "2"};
    auto with = [&](std::vector<std::string> extra) {
        std::vector<std::string> a = common;
        a.insert(a.end(), extra.begin(), extra.end());
        return a;
    };
    const MeasuredRun tiny = run_measured(
        {"render", "builtin:sphere:16", "--size", "256", "-o", dir.file("tiny.png")});
    ASSERT_EQ(tiny.status, 0);
    const MeasuredRun parts =
        run_measured(with({"--max-memory", budget_flag, "-o", dir.file("ooc.png")}));
    ASSERT_EQ(parts.status, 0);
    const MeasuredRun whole =
        run_measured(with({"--max-memory", "2G", "-o", dir.file("whole.png")}));
    ASSERT_EQ(whole.status, 0);
    EXPECT_EQ(testing::read_file(dir.file("ooc.png")),
              testing::read_file(dir.file("whole.png")));
    std::printf(
        "peak resident memory: %.0f MB out of core (budget %.0f MB), %.0f MB in "
        "memory, %.0f MB for a tiny volume\n",
        double(parts.peak_bytes) * 1e-6, double(budget) * 1e-6,
        double(whole.peak_bytes) * 1e-6, double(tiny.peak_bytes) * 1e-6);
    if (!testing::kAddressSanitizer) {
        EXPECT_LE(parts.peak_bytes - tiny.peak_bytes, budget + budget / 4);
    }
}

}  // namespace
}  // namespace volvis
