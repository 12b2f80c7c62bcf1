#include "volvis/io/voreen_dat.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;
using testing::write_file;
using testing::classic::error_of;
using testing::classic::expect_same_voxels;
using testing::classic::known_volume;
using testing::classic::le16;
using testing::classic::names_file_and_problem;

const std::string kHeader =
    "# a comment\nObjectFileName:\tdata/v.raw\nTaggedFileName: ---\nResolution:  3 1 2\n"
    "SliceThickness: 0.5 1 2.5\nFormat:\t\tUSHORT\nObjectModel: I\n";

std::span<const std::byte> bytes_of(const std::string& s) {
    return std::as_bytes(std::span(s.data(), s.size()));
}

// A header in `dir` whose data file lies in a subfolder, as ObjectFileName says.
std::string write_volume_files(const ScratchDir& dir, const std::string& header,
                               const std::string& data) {
    std::filesystem::create_directories(dir.path() / "data");
    write_file(dir.file("data/v.raw"), data);
    write_file(dir.file("v.dat"), header);
    return dir.file("v.dat");
}

std::string with(const std::string& from, const std::string& to) {
    std::string header = kHeader;
    header.replace(header.find(from), from.size(), to);
    return header;
}

TEST(VoreenDat, ReadsTheDataFileRelativeToTheHeader) {
    ScratchDir dir;
    std::string path = write_volume_files(dir, kHeader, le16({1, 2, 3, 4, 5, 60000}));
    Volume v = read_volume(path);
    EXPECT_EQ(v.dims(), Vec3i(3, 1, 2));
    EXPECT_EQ(v.type(), VoxelType::UInt16);
    EXPECT_EQ(v.spacing(), Vec3f(0.5f, 1.f, 2.5f));
    EXPECT_EQ(v.value(0, 0, 1), 4.f);
    EXPECT_EQ(v.range().max, 60000.f);
}

TEST(VoreenDat, ReadsUcharWithoutSliceThickness) {
    ScratchDir dir;
    std::string path = write_volume_files(
        dir, "ObjectFileName: data/v.raw\nResolution: 2 2 1\nFormat: UCHAR",
        "\x01\x02\x03\x04");
    Volume v = read_volume(path);
    EXPECT_EQ(v.type(), VoxelType::UInt8);
    EXPECT_EQ(v.spacing(), Vec3f(1.f, 1.f, 1.f));
    EXPECT_EQ(v.value(1, 1, 0), 4.f);
}

TEST(VoreenDat, RoundTripsEveryType) {
    for (VoxelType type :
         {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32}) {
        SCOPED_TRACE(std::string(to_string(type)));
        ScratchDir dir;
        Volume original = known_volume(type);
        write_volume(original, dir.file("r.dat"));
        EXPECT_TRUE(std::filesystem::exists(dir.file("r.raw")));
        Volume back = read_volume(dir.file("r.dat"));
        EXPECT_EQ(back.type(), type);
        expect_same_voxels(back, original);
    }
}

TEST(VoreenDat, SniffsTextWithAnObjectFileName) {
    EXPECT_TRUE(sniff_voreen_dat(bytes_of(kHeader), kHeader.size()));
    EXPECT_FALSE(sniff_voreen_dat(bytes_of("Resolution: 1 1 1\n"), 18));
    std::string binary = str_cat("ObjectFileName: x\n", std::string("\0\1", 2));
    EXPECT_FALSE(sniff_voreen_dat(bytes_of(binary), binary.size()));
}

struct BadHeader {
    const char* name;
    std::string header;
    std::string data;
    const char* problem;
};
// Test listings show the case's name rather than its bytes.
void PrintTo(const BadHeader& bad, std::ostream* out) { *out << bad.name; }

class VoreenDatBadInput : public ::testing::TestWithParam<BadHeader> {};

TEST_P(VoreenDatBadInput, IsOneLineNamingTheFile) {
    ScratchDir dir;
    std::string path = write_volume_files(dir, GetParam().header, GetParam().data);
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path); }), path,
                                       GetParam().problem));
}

const std::string kData = le16({1, 2, 3, 4, 5, 6});

INSTANTIATE_TEST_SUITE_P(
    VoreenDat, VoreenDatBadInput,
    ::testing::Values(
        BadHeader{"missing_data_file", with("data/v.raw", "data/gone.raw"), kData,
                  "data file 'data/gone.raw' (ObjectFileName) not found"},
        BadHeader{"no_resolution", with("Resolution:  3 1 2\n", ""), kData,
                  "no 'Resolution:' line"},
        BadHeader{"zero_resolution", with("3 1 2", "3 0 2"), kData,
                  "must all be positive"},
        BadHeader{"two_resolutions", with("3 1 2", "3 1"), kData, "must be 3 integers"},
        BadHeader{"huge_resolution", with("3 1 2", "3 1 3000000000"), kData, "too large"},
        BadHeader{"unknown_format", with("USHORT", "DOUBLE"), kData,
                  "Format: 'DOUBLE' is not supported"},
        BadHeader{"rgba", with("ObjectModel: I", "ObjectModel: RGBA"), kData,
                  "ObjectModel"},
        BadHeader{"bad_thickness", with("0.5 1 2.5", "0.5 0 2.5"), kData,
                  "SliceThickness"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(VoreenDat, TruncatedDataNamesTheDataFile) {
    ScratchDir dir;
    std::string path = write_volume_files(dir, kHeader, kData.substr(0, 11));
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path); }),
                                       dir.file("data/v.raw"), "truncated"));
}

}  // namespace
}  // namespace volvis::io
