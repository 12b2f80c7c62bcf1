// `volvis bench --json` writes its results as every other output is written (AtomicFile):
// whole, with no temporary left beside it, or not at all with a one-line error.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"

namespace volvis {
namespace {

using testing::ScratchDir;

std::string bench_command(const ScratchDir& dir, const std::string& json) {
    testing::write_file(dir.file("scene.json"),
                        R"({"image": {"width": 16, "height": 16}})");
    return "bench --scene '" + dir.file("scene.json") +
           "' --volume builtin:sphere:8 --frames 1 --json '" + json + "'";
}

TEST(BenchJson, ReplacesTheFileWholeAndLeavesNoTemporary) {
    ScratchDir dir, out;
    std::string json = out.file("results.json");
    testing::write_file(json, "old results");
    testing::CommandResult r = testing::run_volvis(bench_command(dir, json));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json results = nlohmann::json::parse(testing::read_file(json));
    EXPECT_EQ(results["frames"], 1);
    ASSERT_EQ(results["results"].size(), 1u);
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(out.path())) {
        EXPECT_EQ(entry.path().filename(), "results.json");
        ++files;
    }
    EXPECT_EQ(files, 1);
}

TEST(BenchJson, AnUnwritablePathIsAOneLineError) {
    ScratchDir dir;
    std::string json = dir.file("no-such-folder/results.json");
    testing::CommandResult r = testing::run_volvis(bench_command(dir, json));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "volvis: " + json + ": cannot write: No such file or directory\n");
}

}  // namespace
}  // namespace volvis
