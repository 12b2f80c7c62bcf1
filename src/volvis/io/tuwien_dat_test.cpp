#include "volvis/io/tuwien_dat.h"

#include <gtest/gtest.h>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;
using testing::write_file;
using testing::classic::error_of;
using testing::classic::le16;
using testing::classic::names_file_and_problem;

std::span<const std::byte> bytes_of(const std::string& s) {
    return std::as_bytes(std::span(s.data(), s.size()));
}

TEST(TuwienDat, ReadsDimsThenUint16Voxels) {
    ScratchDir dir;
    std::string path = dir.file("v.dat");
    write_file(path, le16({2, 3, 1, 10, 11, 12, 13, 14, 4095}));
    Volume v = read_volume(path);
    EXPECT_EQ(v.dims(), Vec3i(2, 3, 1));
    EXPECT_EQ(v.type(), VoxelType::UInt16);
    EXPECT_EQ(v.value(1, 0, 0), 11.f);
    EXPECT_EQ(v.value(1, 2, 0), 4095.f);
    EXPECT_EQ(v.range().min, 10.f);
}

TEST(TuwienDat, SniffsTheExactSize) {
    std::string file = le16({2, 3, 1, 0, 0, 0, 0, 0, 0});
    EXPECT_TRUE(sniff_tuwien_dat(bytes_of(file), file.size()));
    EXPECT_FALSE(sniff_tuwien_dat(bytes_of(file), file.size() - 1));
    EXPECT_FALSE(sniff_tuwien_dat(bytes_of(file), file.size() + 2));
    std::string zero = le16({0, 3, 1});
    EXPECT_FALSE(sniff_tuwien_dat(bytes_of(zero), 6));
    std::string voreen = "ObjectFileName: a.raw\n";
    EXPECT_FALSE(sniff_tuwien_dat(bytes_of(voreen), voreen.size()));
    EXPECT_FALSE(sniff_tuwien_dat(bytes_of("ab"), 2));
}

struct BadDat {
    const char* name;
    std::string contents;
    const char* problem;
};
// Test listings show the case's name rather than its bytes.
void PrintTo(const BadDat& bad, std::ostream* out) { *out << bad.name; }

class TuwienDatBadInput : public ::testing::TestWithParam<BadDat> {};

TEST_P(TuwienDatBadInput, IsOneLineNamingTheFile) {
    ScratchDir dir;
    std::string path = dir.file(std::string(GetParam().name) + ".dat");
    write_file(path, GetParam().contents);
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path); }), path,
                                       GetParam().problem));
}

INSTANTIATE_TEST_SUITE_P(
    TuwienDat, TuwienDatBadInput,
    ::testing::Values(
        BadDat{
            "truncated", le16({2, 2, 2, 1, 2, 3}),
            "truncated: 2x2x2 uint16 voxels need 16 bytes after the 6-byte header, the "
            "file has 6"},
        BadDat{"too_long", le16({1, 1, 1, 1, 2}), "need 2 bytes after the 6-byte header"},
        BadDat{"zero_dim", le16({2, 0, 2, 1, 2}), "must all be positive"},
        BadDat{"short_header", le16({2, 0}) + "\x01", "shorter than the 6-byte header"},
        BadDat{"text", "Resolution: 1 1 1\nFormat: UCHAR\n",
               "neither a Voreen .dat header (no 'ObjectFileName:' line) nor"},
        BadDat{"empty", "", "empty file"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(TuwienDat, RefusesAVolumeOverTheMemoryBudget) {
    ScratchDir dir;
    std::string path = dir.file("v.dat");
    write_file(path, le16({2, 1, 1, 5, 6}));
    ReadOptions options;
    options.max_memory = 3;
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path, options); }),
                                       path, "memory budget"));
}

}  // namespace
}  // namespace volvis::io
