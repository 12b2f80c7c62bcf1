// `volvis bench --json` writes its results as every other output is written (AtomicFile):
// whole, with no temporary left beside it, or not at all with a one-line error.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"
#include "volvis/io/png.h"

namespace volvis {
namespace {

using testing::ScratchDir;

std::string bench_command(const ScratchDir& dir, const std::string& json,
                          int frames = 1) {
    testing::write_file(dir.file("scene.json"),
                        R"({"image": {"width": 16, "height": 16}})");
    return "bench --scene '" + dir.file("scene.json") +
           "' --volume builtin:sphere:8 --frames " + std::to_string(frames) +
           " --json '" + json + "'";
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

TEST(BenchJson, SeveralThreadCountsReportEachUnderItsOwnName) {
    ScratchDir dir, out;
    std::string json = out.file("results.json");
    testing::CommandResult r =
        testing::run_volvis(bench_command(dir, json, 3) + " --threads 1,2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json results = nlohmann::json::parse(testing::read_file(json));
    EXPECT_EQ(results["threads"], nlohmann::json::array({1, 2}));
    ASSERT_EQ(results["results"].size(), 2u);
    const std::string scene = "builtin:sphere:8/" + dir.file("scene.json");
    EXPECT_EQ(results["results"][0]["name"], scene + "/threads-1");
    EXPECT_EQ(results["results"][1]["name"], scene + "/threads-2");
    // The same views, each traced once per count.
    for (const auto& result : results["results"]) {
        EXPECT_EQ(result["frames_ms"].size(), 3u);
        // Each frame's samples, which add up to the frames' mean.
        ASSERT_EQ(result["frames_samples"].size(), 3u);
        double samples = 0;
        for (const auto& s : result["frames_samples"]) samples += s.get<double>();
        EXPECT_DOUBLE_EQ(samples / 3, result["samples_per_frame"].get<double>());
        EXPECT_GT(result["rays_per_frame"], 0);
        EXPECT_EQ(result["rays_per_frame"], results["results"][0]["rays_per_frame"]);
    }
    EXPECT_NE(r.out.find(scene + "/threads-2 "), std::string::npos) << r.out;
}

// --large and --huge add the per-sample cases: each CT-like size and voxel type at 512^2
// and at (n/2)^2.
TEST(BenchJson, LargeAndHugeListThePerSampleCases) {
    testing::CommandResult r = testing::run_volvis(
        "bench --large --huge --list --filter '^ct-like-2048-u8/mip/'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "ct-like-2048-u8/mip/linear/512\nct-like-2048-u8/mip/linear/1024\n");
    r = testing::run_volvis(
        "bench --large --list --filter '^ct-like-512(-u8)?/composite/'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("ct-like-512-u8/composite/linear/256\n"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("ct-like-512/composite/linear/256\n"), std::string::npos)
        << r.out;
    r = testing::run_volvis("bench --large --list --filter 2048");
    EXPECT_EQ(r.out, "");
}

// Several scenes on one volume: each timed and reported under its own name, each last
// frame saved to its own file, as `volvis render` draws that scene.
TEST(BenchJson, SeveralScenesAreEachTimedAndSavedInOrder) {
    ScratchDir dir;
    const std::string mip = dir.file("mip.json"), composite = dir.file("composite.json");
    testing::write_file(mip, R"({"mode": "mip", "image": {"width": 16, "height": 12}})");
    testing::write_file(composite, R"({"mode": "composite", "view": {"projection":
        "perspective", "azimuth": 40}, "image": {"width": 20, "height": 20}})");
    const std::string json = dir.file("results.json");
    testing::CommandResult r =
        testing::run_volvis("bench --volume builtin:sphere:8 --frames 2 --scene '" + mip +
                            "' '" + composite + "' --save '" + dir.file("a.png") + "' '" +
                            dir.file("b.png") + "' --json '" + json + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json results = nlohmann::json::parse(testing::read_file(json));
    ASSERT_EQ(results["results"].size(), 2u);
    EXPECT_EQ(results["results"][0]["name"], "builtin:sphere:8/" + mip);
    EXPECT_EQ(results["results"][1]["name"], "builtin:sphere:8/" + composite);
    for (const auto& [scene, saved] : {std::pair{mip, "a.png"}, {composite, "b.png"}}) {
        const std::string rendered = dir.file(std::string("render-") + saved);
        testing::CommandResult render = testing::run_volvis(
            "render builtin:sphere:8 --scene '" + scene + "' -o '" + rendered + "'");
        ASSERT_EQ(render.exit_code, 0) << render.err;
        EXPECT_EQ(io::read_png(dir.file(saved)).pixels, io::read_png(rendered).pixels)
            << saved;
    }
}

TEST(BenchJson, SavesMustMatchTheScenesOneToOne) {
    ScratchDir dir;
    testing::CommandResult r =
        testing::run_volvis(bench_command(dir, dir.file("results.json")) + " --save '" +
                            dir.file("a.png") + "' '" + dir.file("b.png") + "'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "volvis: bench: --save needs one file per --scene\n");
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
