// `volvis bench --out-of-core`: cold frames read every part they render, warm frames
// read nothing when the budget holds the whole volume and read again when it does not,
// and the images are those of the volume in memory.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.h"

namespace volvis {
namespace {

using testing::ScratchDir;

constexpr int kSize = 64;
constexpr std::uint64_t kVoxelBytes = std::uint64_t(kSize) * kSize * kSize;

// A uint8 ball of radius 28 voxels (200 inside, 0 outside), written raw.
std::string write_ball(const ScratchDir& dir) {
    const std::string path = dir.file("ball.raw");
    std::vector<char> voxels(kVoxelBytes);
    for (int z = 0; z < kSize; ++z)
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const int dx = 2 * x - kSize + 1, dy = 2 * y - kSize + 1,
                          dz = 2 * z - kSize + 1;
                voxels[std::size_t(x + kSize * (y + kSize * z))] =
                    char(dx * dx + dy * dy + dz * dz <= 56 * 56 ? 200 : 0);
            }
    std::ofstream(path, std::ios::binary)
        .write(voxels.data(), std::streamsize(voxels.size()));
    return path;
}

nlohmann::json bench(const ScratchDir& dir, const std::string& budget) {
    const std::string json = dir.file("ooc.json");
    const testing::CommandResult r =
        testing::run_volvis("bench --out-of-core '" + write_ball(dir) +
                            "' --raw-dims 64x64x64 --raw-type "
                            "uint8 --max-memory " +
                            budget + " --frames 2 --threads 2 --json '" + json + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("mip        warm"), std::string::npos) << r.out;
    return nlohmann::json::parse(testing::read_file(json));
}

const nlohmann::json& mode(const nlohmann::json& results, const std::string& name) {
    for (const nlohmann::json& m : results["modes"])
        if (m["mode"] == name) return m;
    ADD_FAILURE() << "no mode " << name;
    return results;
}

TEST(OutOfCoreBench, WarmFramesReadNothingWhenTheBudgetHoldsTheVolume) {
    ScratchDir dir;
    // Four times the voxels: parts of about four fifths of the volume, all kept.
    const nlohmann::json results = bench(dir, std::to_string(4 * kVoxelBytes));
    const int parts = results["parts"];
    ASSERT_GE(parts, 2);
    for (const char* name : {"composite", "mip"}) {
        SCOPED_TRACE(name);
        const nlohmann::json& m = mode(results, name);
        EXPECT_TRUE(m["same_images"].get<bool>());
        ASSERT_EQ(m["cold"]["bytes_read"].size(), 2u);
        ASSERT_EQ(m["in_memory"]["frames_ms"].size(), 2u);
        for (int d = 0; d < 2; ++d) {
            // Every part holds some of the ball, so both modes render all of them.
            EXPECT_EQ(m["cold"]["parts_loaded"][d], parts);
            EXPECT_GE(m["cold"]["bytes_read"][d], kVoxelBytes);
            EXPECT_LT(m["cold"]["bytes_read"][d], 2 * kVoxelBytes);
            EXPECT_EQ(m["warm"]["parts_loaded"][d], 0);
            EXPECT_EQ(m["warm"]["bytes_read"][d], 0);
        }
    }
}

TEST(OutOfCoreBench, WarmFramesReadAgainWhatTheBudgetCannotHold) {
    ScratchDir dir;
    // A quarter of the voxels: the cache holds a fifth of the volume at most.
    const nlohmann::json results = bench(dir, std::to_string(kVoxelBytes / 4));
    const nlohmann::json& mip = mode(results, "mip");
    EXPECT_TRUE(mip["same_images"].get<bool>());
    for (int d = 0; d < 2; ++d) {
        EXPECT_EQ(mip["cold"]["parts_loaded"][d], results["parts"]);
        EXPECT_GT(mip["warm"]["bytes_read"][d], kVoxelBytes / 2);
    }
}

TEST(OutOfCoreBench, RefusesAVolumeItCannotReadInParts) {
    const testing::CommandResult r =
        testing::run_volvis("bench --out-of-core builtin:sphere:16 --max-memory 1K");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err,
              "volvis: builtin:sphere:16: is neither stored raw nor a Zarr store: "
              "it cannot be read in parts\n");
}

}  // namespace
}  // namespace volvis
