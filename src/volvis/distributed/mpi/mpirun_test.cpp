// Distributed rendering end to end: `mpirun --oversubscribe -np N volvis render ...` on
// this machine, compared with the one-process image, and the failure of one rank.
// Built and registered in ctest only with VOLVIS_MPI; ctest runs them with Open MPI's
// settings for running as root.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "test_support.h"
#include "volvis/io/png.h"
#include "volvis/util/error.h"

namespace volvis {
namespace {

using testing::CommandResult;
using testing::ScratchDir;

CommandResult run(const std::string& command) {
    ScratchDir scratch;
    const std::string out = scratch.file("stdout"), err = scratch.file("stderr");
    const int status =
        std::system((command + " >'" + out + "' 2>'" + err + "' </dev/null").c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = testing::read_file(out);
    r.err = testing::read_file(err);
    return r;
}

std::string volvis() { return str_cat("'", VOLVIS_BINARY, "'"); }

// mpirun, quiet (no notes of its own on stderr), with more ranks than this machine has
// cores if asked, unbound (the ranks share two cores in CI).
std::string launcher() {
    return str_cat("'", VOLVIS_MPIEXEC, "' -q --oversubscribe --bind-to none ");
}
std::string mpirun(int ranks) { return str_cat(launcher(), "-np ", ranks, " "); }

// The largest difference of two PNG images in any channel of any pixel.
int max_difference(const std::string& a, const std::string& b) {
    const io::Rgba8Image x = io::read_png(a), y = io::read_png(b);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    if (x.pixels.size() != y.pixels.size()) return 256;
    int worst = 0;
    for (std::size_t i = 0; i < x.pixels.size(); ++i)
        worst = std::max(worst, std::abs(int(x.pixels[i]) - int(y.pixels[i])));
    return worst;
}

// A CT-like head of 40^3 voxels as a Voreen .dat and .raw pair (read by offsets), made
// once per test program.
const std::string& ct_volume() {
    static ScratchDir dir;
    static const std::string path = [] {
        CommandResult r = run(
            str_cat(volvis(), " convert builtin:ct-like:40 '", dir.file("ct.raw"), "'"));
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return dir.file("ct.dat");
    }();
    return path;
}

// Each mode with the flags it reads (a flag a mode does not read is refused): early
// termination off where the mode composites.
struct Mode {
    const char* name;
    const char* flags;
    bool jitters = true;  // the slicer takes one sample on its plane
};
constexpr Mode kModes[] = {
    {"slicer", "--mode slicer", false},
    {"mip", "--mode mip"},
    {"composite",
     "--mode composite --shading phong --interp cubic --tf ct-bone --early-termination "
     "1"},
    {"iso", "--mode iso --shading phong --iso 120"},
    {"tf2d", "--mode tf2d --early-termination 1"},
};

// Every mode, both projections, jitter on and off; small images.
std::string common_flags() { return "--size 48 --azimuth 37 --elevation 21 --threads 1"; }

// The image of `ranks` ranks against the one-process image, within one 8-bit step.
void expect_same_image(const std::string& volume, const std::string& flags, int ranks) {
    ScratchDir dir;
    const std::string one = dir.file("one.png"), many = dir.file("many.png");
    CommandResult r =
        run(str_cat(volvis(), " render '", volume, "' ", flags, " -o ", one));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run(
        str_cat(mpirun(ranks), volvis(), " render '", volume, "' ", flags, " -o ", many));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const int difference = max_difference(one, many);
    std::printf("%d ranks, %s: largest difference %d/255\n", ranks, flags.c_str(),
                difference);
    EXPECT_LE(difference, 1) << flags;
}

class MpiRender : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(MpiRender, EqualsTheOneProcessImage) {
    const auto [ranks, mode] = GetParam();
    for (const char* projection : {"orthographic", "perspective"})
        for (const char* jitter : {"", " --jitter"}) {
            if (*jitter && !kModes[mode].jitters) continue;
            expect_same_image(ct_volume(),
                              str_cat(kModes[mode].flags, " --projection ", projection,
                                      jitter, " ", common_flags()),
                              ranks);
        }
}

INSTANTIATE_TEST_SUITE_P(Ranks, MpiRender,
                         ::testing::Combine(::testing::Values(2, 3, 4),
                                            ::testing::Range(0, 5)),
                         [](const auto& info) {
                             return str_cat(std::get<0>(info.param), "_ranks_",
                                            kModes[std::get<1>(info.param)].name);
                         });

// A built-in volume has no file to read by offsets: rank 0 makes it and scatters it.
TEST(MpiRender, ScattersAVolumeReadWhole) {
    for (const char* mode :
         {"--mode composite --early-termination 1", "--mode mip", "--mode iso"})
        expect_same_image("builtin:marschner-lobb:33",
                          str_cat(mode, " ", common_flags(), " --step 0.5"), 3);
}

// The CT-like head's voxels under a NRRD header in a patient's frame (axial slices stored
// as coronal ones: LIP), read by offsets: every rank renders the anatomical view that
// one process does, which is not the view of the same voxels without the orientation.
TEST(MpiRender, AnOrientedFileGetsTheAnatomicalView) {
    ScratchDir dir;
    const std::string header = dir.file("ct.nhdr");
    testing::write_file(
        header,
        str_cat("NRRD0004\ntype: uint8\ndimension: 3\n"
                "sizes: 40 40 40\n"
                "space: left-posterior-superior\n"
                "space directions: (1,0,0) (0,0,-1) (0,1,0)\n"
                "space origin: (0,0,0)\nencoding: raw\n"
                "data file: ",
                std::filesystem::path(ct_volume()).replace_extension(".raw").string(),
                "\n"));
    const std::string flags = str_cat(kModes[2].flags, " ", common_flags());
    expect_same_image(header, flags, 3);
    const std::string oriented = dir.file("oriented.png"), plain = dir.file("plain.png");
    for (auto [volume, image] :
         {std::pair{header, oriented}, std::pair{ct_volume(), plain}})
        ASSERT_EQ(run(str_cat(volvis(), " render '", volume, "' ", flags, " -o ", image))
                      .exit_code,
                  0);
    EXPECT_GT(max_difference(oriented, plain), 16);
}

// One rank (the whole volume as its part) and eight, more than the 40^3 volume has
// cells along an axis for a single cut.
TEST(MpiRender, OneAndEightRanks) {
    for (int ranks : {1, 8})
        for (const Mode& mode : {kModes[2], kModes[3]})
            expect_same_image(ct_volume(),
                              str_cat(mode.flags, " --projection perspective --jitter ",
                                      common_flags()),
                              ranks);
}

int lines(const std::string& text) {
    std::istringstream in(text);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += !line.empty();
    return n;
}

// One rank cannot read its brick (its node has no copy of the file, or a broken one):
// every rank exits non-zero, one line on stderr names the file, and no image is written.
TEST(MpiRender, ARankThatCannotReadItsBrickFailsTheJob) {
    ScratchDir dir;
    const std::string good = ct_volume(), output = dir.file("out.png");
    const std::string truncated_raw = dir.file("ct.raw"), truncated = dir.file("ct.dat");
    std::filesystem::copy_file(good, truncated);
    std::filesystem::copy_file(std::filesystem::path(good).replace_extension(".raw"),
                               truncated_raw);
    std::filesystem::resize_file(truncated_raw, 1000);
    // The file each failure names: the header's data file where that is the broken one.
    const std::pair<std::string, std::string> cases[] = {
        {dir.file("missing.dat"), dir.file("missing.dat")}, {truncated, truncated_raw}};
    for (const auto& [bad, named] : cases) {
        // Open MPI's MPMD form: rank 1 gets the bad file, ranks 0 and 2 the good one.
        auto rank = [&](const std::string& volume) {
            return str_cat("-np 1 ", volvis(), " render '", volume, "' ", common_flags(),
                           " -o '", output, "'");
        };
        CommandResult r =
            run(str_cat(launcher(), rank(good), " : ", rank(bad), " : ", rank(good)));
        EXPECT_NE(r.exit_code, 0);
        EXPECT_EQ(lines(r.err), 1) << r.err;
        EXPECT_EQ(r.err.rfind("volvis: " + named + ": ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find("(rank 1 of 3)"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(output));
    }
}

// As with one process, no output may be one of the files read: the header, its data file
// (read by offsets), or the scene file. The job fails before anything is written.
TEST(MpiRender, NeverWritesOverAFileItReads) {
    ScratchDir dir;
    const std::string header = dir.file("ct.dat"), data = dir.file("ct.raw");
    std::filesystem::copy_file(ct_volume(), header);
    std::filesystem::copy_file(
        std::filesystem::path(ct_volume()).replace_extension(".raw"), data);
    const std::string scene = dir.file("scene.json");
    ASSERT_EQ(run(str_cat(volvis(), " render '", header, "' ", common_flags(), " -o '",
                          dir.file("a.png"), "' --dump-scene '", scene, "'"))
                  .exit_code,
              0);
    const std::string before = testing::read_file(data);
    for (const std::string& output : {header, data, scene}) {
        const std::string kept = testing::read_file(output);
        CommandResult r = run(str_cat(mpirun(2), volvis(), " render '", header,
                                      "' --scene '", scene, "' -o '", output, "'"));
        EXPECT_NE(r.exit_code, 0) << output;
        EXPECT_EQ(lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("would overwrite the input"), std::string::npos) << r.err;
        EXPECT_EQ(testing::read_file(output), kept) << output;
    }
    EXPECT_EQ(testing::read_file(data), before);
}

}  // namespace
}  // namespace volvis
