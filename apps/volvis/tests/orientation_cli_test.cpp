// `volvis info` and `volvis convert` on files that place their voxels in a patient: the
// orientation printed, carried from one format to another, and the note where the
// output cannot hold it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"

namespace volvis {
namespace {

using testing::run_volvis;
using testing::ScratchDir;
using testing::write_file;

// A NRRD in RAS space whose i axis points anterior, j left and k superior: in LPS its
// axes are (0, -1, 0), (1, 0, 0), (0, 0, 1), "ALS", and its origin (-10.5, 20.25, 30).
std::string ras_nrrd() {
    std::string voxels(24 * 2, '\0');
    return "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\n"
           "space: right-anterior-superior\n"
           "space directions: (0,0.5,0) (-0.75,0,0) (0,0,2)\n"
           "space origin: (10.5,-20.25,30)\nendian: little\nencoding: raw\n\n" +
           voxels;
}

std::string shell_quoted(const std::string& path) { return "'" + path + "'"; }

TEST(InfoOrientation, PrintsOriginAxesAndTheAnatomicalCode) {
    ScratchDir dir;
    std::string path = dir.file("ras.nrrd");
    write_file(path, ras_nrrd());
    testing::CommandResult result = run_volvis("info " + shell_quoted(path));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    for (const char* line : {"\norigin:  (-10.5, 20.25, 30) mm\n",
                             "\naxes:    i (0, -1, 0), j (1, 0, 0), k (0, 0, 1) (LPS)\n",
                             "\nanatomy: ALS\n"})
        EXPECT_NE(result.out.find(line), std::string::npos) << line << result.out;

    result = run_volvis("info --json " + shell_quoted(path));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    nlohmann::json info = nlohmann::json::parse(result.out);
    EXPECT_EQ(info["orientation"]["origin"], nlohmann::json({-10.5, 20.25, 30.0}));
    EXPECT_EQ(info["orientation"]["axes"][0], nlohmann::json({0.0, -1.0, 0.0}));
    EXPECT_EQ(info["orientation"]["anatomy"], "ALS");
}

TEST(InfoOrientation, NothingForAFileWithout) {
    testing::CommandResult result = run_volvis("info builtin:sphere:8");
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(result.out.find("origin:"), std::string::npos) << result.out;
    EXPECT_EQ(result.out.find("anatomy:"), std::string::npos) << result.out;
}

TEST(ConvertOrientation, CarriesItThroughEveryFormatThatHoldsIt) {
    ScratchDir dir;
    std::string in = dir.file("ras.nrrd");
    write_file(in, ras_nrrd());
    std::string from = in;
    // A chain NRRD -> MetaImage -> NIfTI -> NRRD: every step keeps the orientation.
    for (const char* name : {"a.mha", "b.nii.gz", "c.mhd", "d.nii", "e.nhdr"}) {
        std::string out = dir.file(name);
        testing::CommandResult result =
            run_volvis("convert " + shell_quoted(from) + " " + shell_quoted(out));
        ASSERT_EQ(result.exit_code, 0) << name << result.err;
        EXPECT_EQ(result.err.find("note:"), std::string::npos) << name << result.err;
        from = out;
    }
    testing::CommandResult result = run_volvis("info " + shell_quoted(from));
    EXPECT_NE(result.out.find("\norigin:  (-10.5, 20.25, 30) mm\n"), std::string::npos)
        << result.out;
    EXPECT_NE(result.out.find("\nanatomy: ALS\n"), std::string::npos) << result.out;
}

TEST(ConvertOrientation, SaysWhereTheOutputCannotHoldIt) {
    ScratchDir dir;
    std::string in = dir.file("ras.nrrd");
    write_file(in, ras_nrrd());
    for (const char* name : {"a.fld", "b.ome.zarr"}) {
        testing::CommandResult result = run_volvis("convert " + shell_quoted(in) + " " +
                                                   shell_quoted(dir.file(name)));
        ASSERT_EQ(result.exit_code, 0) << name << result.err;
        EXPECT_NE(result.err.find("cannot hold the volume's orientation (ALS"),
                  std::string::npos)
            << name << result.err;
    }
}

}  // namespace
}  // namespace volvis
