// `volvis info` and `volvis convert` on the classic formats, run as the user runs them.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {
namespace {

using testing::CommandResult;
using testing::run_volvis;
using testing::ScratchDir;
using testing::write_file;
using testing::classic::expect_same_voxels;
using testing::classic::le16;

std::string shell_quoted(const std::string& path) { return "'" + path + "'"; }

// A 3x2x2 short field holding 0 1 2 300 4 5 6 7 8 9 10 -1 (mean 29.25).
std::string known_field() {
    return "# AVS field file\nndim=3\ndim1=3\ndim2=2\ndim3=2\nnspace=3\nveclen=1\n"
           "data=short\nfield=uniform\nmin_ext=0 0 0\nmax_ext=1 0.5 4\n\f\f" +
           le16({0, 1, 2, 300, 4, 5, 6, 7, 8, 9, 10, 0xffff});
}

// Passes if the command failed with exactly one line on stderr that names `file`.
::testing::AssertionResult failed_with_one_line(const CommandResult& r,
                                                const std::string& file) {
    if (r.exit_code == 0) return ::testing::AssertionFailure() << "exit code 0";
    if (!r.err.starts_with("volvis: ") || !r.err.ends_with("\n") ||
        r.err.find('\n') != r.err.size() - 1)
        return ::testing::AssertionFailure()
               << "stderr is not one 'volvis: ' line: " << r.err;
    if (r.err.find(file) == std::string::npos)
        return ::testing::AssertionFailure()
               << "stderr does not name " << file << ": " << r.err;
    return ::testing::AssertionSuccess();
}

TEST(InfoCommand, PrintsDimsSpacingTypeRangeMeanAndHistogram) {
    ScratchDir dir;
    write_file(dir.file("v.fld"), known_field());
    CommandResult r = run_volvis("info " + shell_quoted(dir.file("v.fld")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("dims:    3 x 2 x 2\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("spacing: 0.5 x 0.5 x 4\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("type:    int16\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("range:   -1 .. 300\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("mean:    29.25\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("histogram (16 bins"), std::string::npos) << r.out;
    EXPECT_EQ(r.err, "");
}

TEST(InfoCommand, JsonHoldsTheSameFacts) {
    ScratchDir dir;
    write_file(dir.file("v.fld"), known_field());
    CommandResult r = run_volvis("info --json " + shell_quoted(dir.file("v.fld")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json info = nlohmann::json::parse(r.out);
    EXPECT_EQ(info["dims"], nlohmann::json({3, 2, 2}));
    EXPECT_EQ(info["spacing"], nlohmann::json({0.5, 0.5, 4.0}));
    EXPECT_EQ(info["type"], "int16");
    EXPECT_EQ(info["range"]["min"], -1.0);
    EXPECT_EQ(info["range"]["max"], 300.0);
    EXPECT_EQ(info["mean"], 29.25);
    ASSERT_EQ(info["histogram"].size(), 16u);
    // Bins of width 301/16: eleven values in the first, 300 in the last.
    EXPECT_EQ(info["histogram"][0]["count"], 11);
    EXPECT_EQ(info["histogram"][15]["count"], 1);
    EXPECT_EQ(info["histogram"][0]["lower"], -1.0);
    EXPECT_EQ(info["histogram"][15]["upper"], 300.0);
}

TEST(InfoCommand, ReadsRawDataWithTheLayoutOptions) {
    ScratchDir dir;
    write_file(dir.file("v.bin"), std::string("\x00\x01\x00\x02\x00\x03", 6));
    CommandResult r = run_volvis(
        "info --raw-dims 3x1x1 --raw-type uint16 --byte-order big "
        "--spacing 1,2,3.5 --max-memory 1K " +
        shell_quoted(dir.file("v.bin")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("spacing: 1 x 2 x 3.5\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("range:   1 .. 3\n"), std::string::npos) << r.out;
}

TEST(ConvertCommand, FldToRawAndBackIsIdentical) {
    ScratchDir dir;
    write_file(dir.file("v.fld"), known_field());
    CommandResult r = run_volvis("convert " + shell_quoted(dir.file("v.fld")) + " " +
                                 shell_quoted(dir.file("v.raw")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_volvis("convert " + shell_quoted(dir.file("v.dat")) + " " +
                   shell_quoted(dir.file("w.fld")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Volume original = read_volume(dir.file("v.fld"));
    expect_same_voxels(read_volume(dir.file("v.dat")), original);
    expect_same_voxels(read_volume(dir.file("w.fld")), original);
}

TEST(ConvertCommand, CtHeadStackToFldIsVoxelIdentical) {
    VOLVIS_REQUIRE_DATASETS();
    ScratchDir dir;
    std::string stack = testing::dataset_path("CThead/CThead");
    CommandResult r = run_volvis(
        "convert --slice-stack --raw-dims 256x256 --raw-type int16 "
        "--byte-order big --spacing 1,1,2 " +
        shell_quoted(stack) + " " + shell_quoted(dir.file("head.fld")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ReadOptions options;
    options.raw =
        RawLayout{{256, 256, 0}, VoxelType::Int16, ByteOrder::Big, 0, {1, 1, 2}};
    options.slice_stack = true;
    expect_same_voxels(read_volume(dir.file("head.fld")), read_volume(stack, options));
}

TEST(ConvertCommand, GzipToAFormatThatCannotCompressLeavesNoFile) {
    ScratchDir dir;
    write_file(dir.file("v.fld"), known_field());
    std::string out = dir.file("out.fld");
    CommandResult r = run_volvis("convert --gzip " + shell_quoted(dir.file("v.fld")) +
                                 " " + shell_quoted(out));
    EXPECT_TRUE(failed_with_one_line(r, out));
    EXPECT_FALSE(std::filesystem::exists(out));
}

// Bad input: through both commands, one line naming the file, no output file.
struct BadFile {
    const char* name;  // the file's name, which picks the reader by extension
    std::string contents;
    const char* options;
};
// Test listings show the case's name rather than its bytes.
void PrintTo(const BadFile& bad, std::ostream* out) { *out << bad.name; }

class BadInputThroughTheBinary : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadInputThroughTheBinary, FailsWithOneLineAndNoOutput) {
    ScratchDir dir;
    std::string in = dir.file(GetParam().name);
    write_file(in, GetParam().contents);
    std::string out = dir.file("out.fld");
    std::string options = GetParam().options;
    EXPECT_TRUE(
        failed_with_one_line(run_volvis("info " + options + shell_quoted(in)), in));
    EXPECT_TRUE(failed_with_one_line(
        run_volvis("convert " + options + shell_quoted(in) + " " + shell_quoted(out)),
        in));
    EXPECT_FALSE(std::filesystem::exists(out));
    // Nothing beside the input either: no temporary left over.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                            std::filesystem::directory_iterator()),
              1);
}

const std::string kField = known_field();

INSTANTIATE_TEST_SUITE_P(
    ClassicFormats, BadInputThroughTheBinary,
    ::testing::Values(
        BadFile{"truncated.fld", kField.substr(0, kField.size() - 1), ""},
        BadFile{"disagree.fld", kField + "extra", ""},
        BadFile{"zero.fld", "ndim=3\ndim1=0\ndim2=1\ndim3=1\ndata=byte\n\f\f", ""},
        BadFile{
            "overflow.fld",
            "ndim=3\ndim1=9999999999\ndim2=9999999999\ndim3=9999999999\ndata=short\n\f\f",
            ""},
        BadFile{"type.fld", "ndim=3\ndim1=1\ndim2=1\ndim3=1\ndata=double\n\f\fxxxxxxxx",
                ""},
        BadFile{"ndim.fld", "ndim=2\ndim1=1\ndim2=1\ndata=byte\n\f\fx", ""},
        BadFile{"veclen.fld",
                "ndim=3\ndim1=1\ndim2=1\ndim3=1\nveclen=3\ndata=byte\n\f\fxxx", ""},
        BadFile{"budget.fld", kField, "--max-memory 16 "},
        BadFile{"missing_data.dat",
                "ObjectFileName: nowhere.raw\nResolution: 1 1 1\n"
                "Format: UCHAR\n",
                ""},
        BadFile{"truncated_tuwien.dat", le16({4, 4, 4, 1, 2, 3}), ""},
        BadFile{"short.raw", "abc", "--raw-dims 2x2x1 --raw-type uint8 "},
        BadFile{"budget.raw", "abcd",
                "--raw-dims 2x2x1 --raw-type uint8 --max-memory 3 "},
        BadFile{"notes.txt", "These are my notes.\nNot a volume.\n", ""},
        BadFile{"image.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), ""},
        BadFile{"empty", "", ""}, BadFile{"empty.fld", "", ""}),
    [](const auto& info) {
        std::string name = info.param.name;
        std::replace(name.begin(), name.end(), '.', '_');
        return name;
    });

TEST(VolumeOptions, LayoutOptionsNeedRawDims) {
    CommandResult r = run_volvis("info --raw-type uint8 builtin:sphere:8");
    EXPECT_TRUE(failed_with_one_line(r, "--raw-type"));
    EXPECT_NE(r.err.find("needs --raw-dims"), std::string::npos) << r.err;
}

TEST(VolumeOptions, MalformedValuesNameTheOption) {
    struct Case {
        const char* args;
        const char* message;  // the start of the one line after "volvis: "
    };
    for (const Case& c : std::initializer_list<Case>{
             {"--max-memory 8X", "--max-memory: '8X' is not a positive size"},
             {"--max-memory 0", "--max-memory: '0' is not a positive size"},
             {"--raw-dims 4x0x4 --raw-type uint8", "--raw-dims: '4x0x4' has '0'"},
             {"--raw-dims 4x4 --raw-type uint8", "--raw-dims: '4x4' is malformed"},
             {"--raw-dims 4x4x4", "--raw-dims: needs --raw-type"},
             {"--raw-dims 4x4x4 --raw-type complex64",
              "--raw-type: unknown voxel type 'complex64'"},
             {"--raw-dims 4x4x4 --raw-type uint8 --byte-order middle",
              "--byte-order: unknown byte order 'middle'"},
             {"--raw-dims 4x4x4 --raw-type uint8 --spacing 1,0,1",
              "--spacing: '1,0,1' must be three positive numbers"}}) {
        SCOPED_TRACE(c.args);
        CommandResult r = run_volvis(std::string("info ") + c.args + " somefile");
        EXPECT_TRUE(failed_with_one_line(r, ""));
        EXPECT_TRUE(r.err.starts_with(std::string("volvis: ") + c.message)) << r.err;
    }
}

}  // namespace
}  // namespace volvis::io
