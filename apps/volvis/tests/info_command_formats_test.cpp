// `volvis info` on DICOM folders, NRRD and MetaImage files, run as the user runs it: the
// series choice, and a reader's error as one line naming the file.
#include <gtest/gtest.h>

#include <string>

#include "test_support.h"
#include "volvis/io/dicom_test_support.h"
#include "volvis/io/nrrd_mha_test_support.h"

namespace volvis::io {
namespace {

using namespace testing::dicom;
using testing::ScratchDir;
using testing::tiny_header;
using testing::tiny_nrrd;
using testing::write_file;

TEST(Dicom, CommandLineChoosesASeries) {
    ScratchDir dir;
    write_series(dir, SliceSpec{}, 3);
    SliceSpec scout;
    scout.series = "1.2.826.0.1.3680043.9.7777.2";
    write_slice(dir.file("scout.dcm"), scout, slice_pixels(0));
    // native(), a reference, not string(): GCC 12 warns falsely (-Wrestrict) on
    // "'" + a temporary string here.
    std::string folder = "'" + dir.path().native() + "'";
    testing::CommandResult result = testing::run_volvis("info " + folder);
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_NE(result.err.find("choose one with --series"), std::string::npos)
        << result.err;
    result =
        testing::run_volvis("info " + folder + " --series 1.2.826.0.1.3680043.9.7777.1");
    EXPECT_EQ(result.exit_code, 0) << result.err;
    EXPECT_NE(result.out.find("dims:    3 x 2 x 3"), std::string::npos) << result.out;
}

TEST(NrrdBadInput, CommandLineReportsOneLine) {
    ScratchDir dir;
    std::string path = dir.file("bad.nrrd");
    write_file(path, tiny_nrrd("encoding: raw\n", "\1"));
    testing::CommandResult result = testing::run_volvis("info '" + path + "'");
    EXPECT_NE(result.exit_code, 0);
    EXPECT_NE(result.err.find(path), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("truncated"), std::string::npos) << result.err;
    ASSERT_FALSE(result.err.empty());
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
}

TEST(MetaImageBadInput, CommandLineReportsOneLine) {
    ScratchDir dir;
    std::string path = dir.file("bad.mha");
    write_file(path, tiny_header("ElementType = MET_STRING\n") + "12345678");
    testing::CommandResult result = testing::run_volvis("info '" + path + "'");
    EXPECT_NE(result.exit_code, 0);
    EXPECT_NE(result.err.find(path), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("MET_STRING"), std::string::npos) << result.err;
    ASSERT_FALSE(result.err.empty());
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
}

}  // namespace
}  // namespace volvis::io
