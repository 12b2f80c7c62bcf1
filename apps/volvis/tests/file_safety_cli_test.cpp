// `volvis convert`, `render` and `bench` never write over a file they read, write devices,
// FIFOs and standard output ("-") in place, and keep symbolic links: run as the user
// runs them.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"

namespace volvis::io {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;
using testing::read_file;
using testing::run_volvis;
using testing::ScratchDir;
using testing::write_file;
using testing::classic::be16;

std::string shell_quoted(const std::string& path) { return "'" + path + "'"; }

std::set<std::string> entries_of(const fs::path& folder) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder))
        names.insert(entry.path().filename().string());
    return names;
}

// Passes if the command failed with one line on stderr that contains `part`.
::testing::AssertionResult failed_saying(const CommandResult& r,
                                         const std::string& part) {
    if (r.exit_code == 0) return ::testing::AssertionFailure() << "exit code 0";
    if (!r.err.starts_with("volvis: ") || r.err.find('\n') != r.err.size() - 1)
        return ::testing::AssertionFailure() << "stderr is not one line: " << r.err;
    if (r.err.find(part) == std::string::npos)
        return ::testing::AssertionFailure()
               << "stderr lacks '" << part << "': " << r.err;
    return ::testing::AssertionSuccess();
}

const std::string kBigEndianVoxels = be16({1, 2, 3, 4, 5, 6, 7, 256});

class ConvertOntoItsInput : public ::testing::TestWithParam<const char*> {};

// Each output below writes (or names) a file that the input reads; each is refused before
// anything is written, and the input keeps its bytes.
TEST_P(ConvertOntoItsInput, IsRefusedAndTheInputKeepsItsBytes) {
    ScratchDir dir;
    write_file(dir.file("be.nhdr"),
               "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
               "encoding: raw\ndata file: be.raw\n");
    write_file(dir.file("be.raw"), kBigEndianVoxels);
    write_file(dir.file("ct.mhd"),
               "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_SHORT\n"
               "BinaryDataByteOrderMSB = True\nElementDataFile = ct.raw\n");
    write_file(dir.file("ct.raw"), kBigEndianVoxels);
    fs::create_hard_link(dir.file("be.raw"), dir.file("hard.raw"));
    fs::create_symlink("be.raw", dir.file("soft.raw"));
    std::set<std::string> before = entries_of(dir.path());
    std::string arguments = GetParam();
    std::string in = arguments.substr(0, arguments.find(' '));
    std::string out = arguments.substr(arguments.find(' ') + 1);
    CommandResult r = run_volvis("convert " + shell_quoted(dir.file(in)) + " " +
                                 shell_quoted(dir.file(out)));
    EXPECT_TRUE(failed_saying(r, "would overwrite the input")) << r.out;
    EXPECT_TRUE(failed_saying(r, dir.file(out)));
    EXPECT_EQ(read_file(dir.file("be.raw")), kBigEndianVoxels);
    EXPECT_EQ(read_file(dir.file("ct.raw")), kBigEndianVoxels);
    EXPECT_EQ(entries_of(dir.path()), before);
}

INSTANTIATE_TEST_SUITE_P(
    DetachedHeaders, ConvertOntoItsInput,
    ::testing::Values("be.nhdr be.mhd",    // be.mhd's data file is be.raw
                      "be.nhdr be.dat",    // so is be.dat's
                      "be.nhdr be.raw",    // the data file itself, with be.dat beside
                      "be.nhdr be.nhdr",   // the header itself
                      "ct.mhd ct.raw",     // a big-endian MetaImage onto its data
                      "ct.mhd ct.nhdr",    // ct.nhdr's data file is ct.raw
                      "be.nhdr hard.raw",  // be.raw under a second name
                      "be.nhdr soft.raw",  // be.raw through a symbolic link
                      "be.nhdr soft.nhdr"  // soft.nhdr's data file soft.raw is be.raw
                      ),
    [](const auto& info) {
        std::string name = info.param;
        for (char& c : name)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return name;
    });

TEST(ConvertCommand, ToAnotherNameItWritesTheVoxelsLittleEndian) {
    ScratchDir dir;
    write_file(dir.file("be.nhdr"),
               "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
               "encoding: raw\ndata file: be.raw\n");
    write_file(dir.file("be.raw"), kBigEndianVoxels);
    CommandResult r = run_volvis("convert " + shell_quoted(dir.file("be.nhdr")) + " " +
                                 shell_quoted(dir.file("le.mhd")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_file(dir.file("le.raw")),
              testing::classic::le16({1, 2, 3, 4, 5, 6, 7, 256}));
    EXPECT_EQ(read_file(dir.file("be.raw")), kBigEndianVoxels);
}

// "-" with --format writes what the file would hold, to standard output; the summary line
// goes to stderr then, and no file called "-" appears.
TEST(ConvertCommand, DashWritesToStandardOutputWhatTheFileWouldHold) {
    ScratchDir dir;
    for (const char* format : {"nrrd", "mha", "fld"}) {
        SCOPED_TRACE(format);
        std::string file = dir.file(std::string("v.") + format);
        CommandResult to_file =
            run_volvis("convert builtin:sphere:8 " + shell_quoted(file));
        ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
        CommandResult to_stdout =
            run_volvis(std::string("convert builtin:sphere:8 - --format ") + format);
        ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
        EXPECT_EQ(to_stdout.out, read_file(file));
        EXPECT_EQ(to_stdout.err, "-: 8 x 8 x 8 float32\n");
    }
    EXPECT_FALSE(fs::exists("-"));
}

TEST(ConvertCommand, DashNeedsAFormatOfOneFile) {
    EXPECT_TRUE(failed_saying(run_volvis("convert builtin:sphere:8 -"),
                              "standard output has no extension"));
    for (const char* format : {"nhdr", "mhd", "dat", "raw"})
        EXPECT_TRUE(failed_saying(
            run_volvis(std::string("convert builtin:sphere:8 - --format ") + format),
            "-: is standard output, and ." + std::string(format) + " writes 2 files"));
    EXPECT_TRUE(failed_saying(run_volvis("convert builtin:sphere:8 - --format png"),
                              "format '.png' cannot be written"));
}

// /dev/full is written in place and fails as a full disk does, once; it stays the device
// it was, and /dev gains no file: neither a temporary nor a data file nor a new name.
TEST(ConvertCommand, DevFullFailsAsAFullDiskAndDevGainsNoFile) {
    struct stat before {};
    if (::stat("/dev/full", &before) != 0 || !S_ISCHR(before.st_mode))
        GTEST_SKIP() << "no /dev/full";
    std::set<std::string> dev = entries_of("/dev");
    CommandResult r = run_volvis("convert builtin:sphere:32 /dev/full --format nrrd");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "volvis: /dev/full: write failed: No space left on device\n");
    EXPECT_TRUE(
        failed_saying(run_volvis("convert builtin:sphere:8 /dev/full --format nhdr"),
                      "is not a regular file"));
    EXPECT_TRUE(failed_saying(run_volvis("convert builtin:sphere:8 /dev/full.nrrd"),
                              "/dev/full.nrrd: cannot write: no such device"));
    struct stat after {};
    ASSERT_EQ(::stat("/dev/full", &after), 0);
    EXPECT_TRUE(S_ISCHR(after.st_mode));
    EXPECT_EQ(after.st_rdev, before.st_rdev);
    EXPECT_EQ(entries_of("/dev"), dev);
}

TEST(ConvertCommand, ASymbolicLinkOutputStaysALinkToTheNewFile) {
    ScratchDir dir;
    fs::create_directory(dir.file("store"));
    write_file(dir.file("store/v.nrrd"), "old");
    fs::create_symlink("store/v.nrrd", dir.file("link.nrrd"));
    CommandResult r =
        run_volvis("convert builtin:sphere:8 " + shell_quoted(dir.file("link.nrrd")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(dir.file("link.nrrd")));
    EXPECT_EQ(read_file(dir.file("store/v.nrrd")),
              run_volvis("convert builtin:sphere:8 - --format nrrd").out);
    EXPECT_EQ(entries_of(dir.path()), (std::set<std::string>{"link.nrrd", "store"}));
    EXPECT_EQ(entries_of(dir.file("store")), std::set<std::string>{"v.nrrd"});
}

// The name is cut short and the line says what the system said, not what
// std::filesystem::filesystem_error would have printed (the whole name, bytes and all).
TEST(ConvertCommand, ANameTooLongForTheSystemIsOneShortLine) {
    ScratchDir dir;
    std::string dat = dir.file("long.dat");
    // The escape character lies beyond the 512 bytes that identify the format.
    write_file(dat, "ObjectFileName: " + std::string(4000, 'x') +
                        "\x1b[2J\nResolution: 1 1 1\nFormat: UCHAR\n");
    CommandResult r = run_volvis("convert " + shell_quoted(dat) + " " +
                                 shell_quoted(dir.file("o.nrrd")));
    EXPECT_TRUE(failed_saying(r, dat + ": data file 'xxx"));
    EXPECT_TRUE(failed_saying(r, "(ObjectFileName): File name too long"));
    EXPECT_LT(r.err.size(), 200u) << r.err;
}

// `volvis render` reads a volume, maybe a scene file and a transfer-function file; its
// PNG and --dump-scene may be none of them, nor each other.
TEST(RenderCommand, NeverWritesOverWhatItReads) {
    ScratchDir dir;
    write_file(dir.file("scene.json"), R"({"image": {"width": 16, "height": 16}})");
    write_file(
        dir.file("tf.json"),
        R"([{"value": 0, "color": [0, 0, 0, 0]}, {"value": 255, "color": [1, 1, 1, 1]}])");
    CommandResult r =
        run_volvis("convert builtin:sphere:8 " + shell_quoted(dir.file("v.fld")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string volume = read_file(dir.file("v.fld"));
    std::set<std::string> before = entries_of(dir.path());
    const std::string render = "render " + shell_quoted(dir.file("v.fld")) + " --scene " +
                               shell_quoted(dir.file("scene.json")) + " --tf " +
                               shell_quoted(dir.file("tf.json"));
    for (const char* output : {"v.fld", "scene.json", "tf.json"}) {
        SCOPED_TRACE(output);
        EXPECT_TRUE(
            failed_saying(run_volvis(render + " -o " + shell_quoted(dir.file(output))),
                          "would overwrite the input"));
        EXPECT_TRUE(
            failed_saying(run_volvis(render + " -o " + shell_quoted(dir.file("out.png")) +
                                     " --dump-scene " + shell_quoted(dir.file(output))),
                          "would overwrite the input"));
    }
    EXPECT_TRUE(
        failed_saying(run_volvis(render + " -o " + shell_quoted(dir.file("out.png")) +
                                 " --dump-scene " + shell_quoted(dir.file("out.png"))),
                      "is also the output"));
    EXPECT_EQ(read_file(dir.file("v.fld")), volume);
    EXPECT_EQ(read_file(dir.file("scene.json")),
              R"({"image": {"width": 16, "height": 16}})");
    EXPECT_EQ(entries_of(dir.path()), before);
}

TEST(RenderCommand, DashWritesThePngToStandardOutput) {
    ScratchDir dir;
    const std::string render = "render builtin:sphere:8 --size 16 --stats -o ";
    CommandResult to_file = run_volvis(render + shell_quoted(dir.file("out.png")));
    ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
    CommandResult to_stdout = run_volvis(render + "-");
    ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
    EXPECT_EQ(to_stdout.out, read_file(dir.file("out.png")));
    EXPECT_NE(to_stdout.err.find("16x16 composite: "), std::string::npos)
        << to_stdout.err;
    EXPECT_FALSE(fs::exists("-"));
    EXPECT_TRUE(failed_saying(run_volvis("render builtin:sphere:8 -o - --dump-scene -"),
                              "is also the output"));
}

TEST(BenchCommand, JsonAndSaveNeverReplaceTheSceneOrTheVolume) {
    ScratchDir dir;
    write_file(dir.file("scene.json"), R"({"image": {"width": 8, "height": 8}})");
    ASSERT_EQ(run_volvis("convert builtin:sphere:8 " + shell_quoted(dir.file("v.fld")))
                  .exit_code,
              0);
    const std::string bench = "bench --frames 1 --scene " +
                              shell_quoted(dir.file("scene.json")) + " --volume " +
                              shell_quoted(dir.file("v.fld"));
    for (const char* option : {"--json", "--save"})
        for (const char* file : {"scene.json", "v.fld"}) {
            SCOPED_TRACE(std::string(option) + " " + file);
            EXPECT_TRUE(failed_saying(
                run_volvis(bench + " " + option + " " + shell_quoted(dir.file(file))),
                "would overwrite the input"));
        }
    EXPECT_EQ(read_file(dir.file("scene.json")),
              R"({"image": {"width": 8, "height": 8}})");
    CommandResult r = run_volvis(bench + " --json -");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["results"].size(), 1u) << r.out;
    EXPECT_NE(r.err.find(" ms "), std::string::npos) << r.err;  // the table, on stderr
}

}  // namespace
}  // namespace volvis::io
