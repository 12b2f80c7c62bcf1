// What the readers and writers promise about files: a read lists every file it read, a
// write lists and checks every file it writes before writing any, never replaces an
// input, never puts a second file beside a device or standard output, and every failure
// is one printable line.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

namespace fs = std::filesystem;

using testing::read_file;
using testing::ScratchDir;
using testing::write_file;
using testing::classic::be16;
using testing::classic::error_of;

// A 2x2x2 int16 volume in big-endian bytes, as `unu save -e raw -en big` writes it.
const std::string kBigEndianVoxels = be16({1, 2, 3, 4, 5, 6, 7, 256});

std::set<std::string> files_in(const ScratchDir& dir) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir.path()))
        names.insert(entry.path().filename().string());
    return names;
}

std::set<std::string> names_of(const FileList& files) {
    std::set<std::string> names;
    for (const std::string& file : files)
        names.insert(fs::path(file).filename().string());
    return names;
}

TEST(ReadVolumeFiles, EachReaderListsTheFilesItRead) {
    ScratchDir dir;
    Volume volume = testing::classic::known_volume(VoxelType::Int16);
    for (const char* name : {"n.nhdr", "a.nrrd", "m.mhd", "a.mha", "v.dat", "f.fld"})
        write_volume(volume, dir.file(name));
    struct Case {
        const char* name;
        std::set<std::string> files;
    };
    for (const Case& c : {Case{"n.nhdr", {"n.nhdr", "n.raw"}}, Case{"a.nrrd", {"a.nrrd"}},
                          Case{"m.mhd", {"m.mhd", "m.raw"}}, Case{"a.mha", {"a.mha"}},
                          Case{"v.dat", {"v.dat", "v.raw"}}, Case{"f.fld", {"f.fld"}}}) {
        SCOPED_TRACE(c.name);
        FileList files;
        read_volume(dir.file(c.name), {}, &files);
        EXPECT_EQ(names_of(files), c.files);
    }
    ReadOptions raw;
    raw.raw = RawLayout{{4, 3, 2}, VoxelType::Int16};
    FileList files;
    read_volume(dir.file("v.raw"), raw, &files);
    EXPECT_EQ(files, FileList{dir.file("v.raw")});
    files.clear();
    read_volume("builtin:sphere:4", {}, &files);
    EXPECT_TRUE(files.empty());
}

TEST(ReadVolumeFiles, ASliceStackListsTheSlicesItRead) {
    ScratchDir dir;
    for (int i = 1; i <= 3; ++i) write_file(dir.file("s." + std::to_string(i)), "abcd");
    ReadOptions options;
    options.slice_stack = true;
    options.raw = RawLayout{{2, 2, 2}, VoxelType::UInt8};  // the first two slices
    FileList files;
    read_volume(dir.file("s"), options, &files);
    EXPECT_EQ(files, (FileList{dir.file("s.1"), dir.file("s.2")}));
}

TEST(VolumeOutputFiles, NameEveryFileTheWriterWrites) {
    struct Case {
        const char* name;
        bool gzip;
        std::set<std::string> files;
    };
    Volume volume = testing::classic::known_volume(VoxelType::Int16);
    for (const Case& c :
         {Case{"v.nrrd", false, {"v.nrrd"}}, Case{"v.nhdr", false, {"v.nhdr", "v.raw"}},
          Case{"v.nhdr", true, {"v.nhdr", "v.raw.gz"}}, Case{"v.mha", false, {"v.mha"}},
          Case{"v.mhd", false, {"v.mhd", "v.raw"}},
          Case{"v.mhd", true, {"v.mhd", "v.zraw"}}, Case{"v.fld", false, {"v.fld"}},
          Case{"v.dat", false, {"v.dat", "v.raw"}},
          Case{"v.raw", false, {"v.raw", "v.dat"}}}) {
        SCOPED_TRACE(c.name);
        ScratchDir dir;
        WriteOptions options;
        options.gzip = c.gzip;
        FileList outputs = volume_output_files(dir.file(c.name), options);
        EXPECT_EQ(names_of(outputs), c.files);
        write_volume(volume, dir.file(c.name), options);
        EXPECT_EQ(files_in(dir), c.files);  // exactly those, no more
    }
    WriteOptions nrrd;
    nrrd.format = "nrrd";
    EXPECT_EQ(volume_output_files("-", nrrd), FileList{"-"});
    EXPECT_THROW(volume_output_files("-"), Error);
    EXPECT_THROW(volume_output_files("v.png"), Error);
}

TEST(VolumeOutputFiles, TheFormatOptionOverridesTheExtension) {
    ScratchDir dir;
    WriteOptions options;
    options.format = ".NHDR";
    Volume volume = testing::classic::known_volume(VoxelType::UInt8);
    write_volume(volume, dir.file("out.bin"), options);
    EXPECT_EQ(files_in(dir), (std::set<std::string>{"out.bin", "out.raw"}));
    testing::classic::expect_same_voxels(read_volume(dir.file("out.bin")), volume);
}

// `volvis convert be.nhdr be.mhd` must not write be.mhd's data file be.raw over be.nhdr's
// big-endian be.raw, which it is reading.
TEST(WriteVolume, RefusesToReplaceAFileTheVolumeWasReadFrom) {
    ScratchDir dir;
    write_file(dir.file("be.nhdr"),
               "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
               "encoding: raw\ndata file: be.raw\n");
    write_file(dir.file("be.raw"), kBigEndianVoxels);
    WriteOptions options;
    Volume volume = read_volume(dir.file("be.nhdr"), {}, &options.inputs);
    std::string message =
        error_of([&] { write_volume(volume, dir.file("be.mhd"), options); });
    EXPECT_EQ(message, dir.file("be.mhd") + ": " + dir.file("be.raw") +
                           ", written with it, would overwrite the input " +
                           dir.file("be.raw") +
                           "; nothing was written (choose another output name)");
    EXPECT_EQ(read_file(dir.file("be.raw")), kBigEndianVoxels);
    EXPECT_EQ(files_in(dir), (std::set<std::string>{"be.nhdr", "be.raw"}));
    // The header itself, and the data file under other names: a hard link, a symbolic one.
    EXPECT_THROW(write_volume(volume, dir.file("be.nhdr"), options), Error);
    fs::create_hard_link(dir.file("be.raw"), dir.file("hard.raw"));
    fs::create_symlink("be.raw", dir.file("soft.raw"));
    EXPECT_THROW(write_volume(volume, dir.file("hard.raw"), options), Error);
    EXPECT_THROW(write_volume(volume, dir.file("soft.mhd"), options), Error);
    EXPECT_EQ(read_file(dir.file("be.raw")), kBigEndianVoxels);
    // Another name is fine.
    write_volume(volume, dir.file("le.mhd"), options);
    testing::classic::expect_same_voxels(read_volume(dir.file("le.mhd")), volume);
}

TEST(WriteVolume, RefusesToPutADataFileBesideStandardOutputOrADevice) {
    WriteOptions nhdr;
    nhdr.format = "nhdr";
    Volume volume = read_volume("builtin:sphere:4");
    std::string message = error_of([&] { write_volume(volume, "/dev/null", nhdr); });
    EXPECT_EQ(message,
              "/dev/null: is not a regular file, and .nhdr writes 2 files, the others "
              "beside it; choose a format of one file (.nrrd, .mha, .fld)");
    EXPECT_FALSE(fs::exists("/dev/null.raw"));
    EXPECT_THROW(write_volume(volume, "-", nhdr), Error);
    EXPECT_FALSE(fs::exists("-.raw"));
    EXPECT_FALSE(fs::exists(".raw"));
}

// A Voreen ObjectFileName longer than a file name may be made std::filesystem throw
// filesystem_error out of read_volume; it is an Error, one line, the name cut short.
TEST(ReadVolumeErrors, ANameTooLongForTheSystemIsAnError) {
    ScratchDir dir;
    std::string dat = dir.file("long.dat");
    write_file(dat, "ObjectFileName: " + std::string(300, 'x') +
                        "\nResolution: 1 1 1\nFormat: UCHAR\n");
    EXPECT_EQ(error_of([&] { read_volume(dat); }),
              dat + ": data file '" + std::string(40, 'x') +
                  "...' (ObjectFileName): File name too long");
}

TEST(ReadVolumeErrors, BytesThatAreNotPrintableAreEscaped) {
    ScratchDir dir;
    std::string nhdr = dir.file("escape.nhdr");
    write_file(nhdr,
               "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"
               "data file: \x1b[2J\xff.raw\n");
    EXPECT_EQ(
        error_of([&] { read_volume(nhdr); }),
        nhdr + ": data file '" + dir.file("\\x1b[2J\\xff.raw") + "' does not exist");
}

// Reading a folder as a scene threw std::ios_base::failure, whose message named nothing.
TEST(ReadSceneErrors, AFolderIsAnErrorThatNamesIt) {
    ScratchDir dir;
    std::string message = error_of([&] { read_scene_file(dir.path().string()); });
    EXPECT_EQ(message,
              dir.path().string() +
                  ": basic_filebuf::underflow error reading the file: Is a directory");
}

}  // namespace
}  // namespace volvis::io
