#include "volvis/io/fld.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;
using testing::write_file;
using testing::classic::error_of;
using testing::classic::expect_same_voxels;
using testing::classic::known_volume;
using testing::classic::le16;
using testing::classic::names_file_and_problem;

// A 3x2x2 short field: the header lines given, two form feeds, then `data`.
std::string field(const std::string& header_lines, const std::string& data) {
    return "# AVS field file\n" + header_lines + "\f\f" + data;
}

const std::string kShortHeader =
    "ndim=3\ndim1=3\ndim2=2\ndim3=2\nnspace=3\nveclen=1\ndata=short\nfield=uniform\n";
const std::string kShortData = le16({0, 1, 2, 300, 4, 5, 6, 7, 8, 9, 10, 65535});

std::span<const std::byte> bytes_of(const std::string& s) {
    return std::as_bytes(std::span(s.data(), s.size()));
}

TEST(Fld, ReadsShortLittleEndianXFastest) {
    ScratchDir dir;
    std::string path = dir.file("v.fld");
    write_file(path, field(kShortHeader, kShortData));
    Volume v = read_fld(path, {});
    EXPECT_EQ(v.dims(), Vec3i(3, 2, 2));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    EXPECT_EQ(v.spacing(), Vec3f(1.f, 1.f, 1.f));
    EXPECT_EQ(v.value(0, 1, 0), 300.f);
    EXPECT_EQ(v.value(2, 1, 1), -1.f);  // 0xffff as a signed short
    EXPECT_EQ(v.range().min, -1.f);
    EXPECT_EQ(v.range().max, 300.f);
}

TEST(Fld, ReadsBytesCommentsExtentsAndIgnoresOtherKeys) {
    ScratchDir dir;
    std::string path = dir.file("v.fld");
    write_file(path, field("ndim = 3   # three axes\r\ndim1=2\ndim2=3\ndim3=1\n"
                           "label=density\nDATA=byte # unsigned\n"
                           "min_ext=0 -1 5\nmax_ext=0.5 2 5\n",
                           std::string("\x01\x02\x03\x04\x05\xff", 6)));
    Volume v = read_fld(path, {});
    EXPECT_EQ(v.dims(), Vec3i(2, 3, 1));
    EXPECT_EQ(v.type(), VoxelType::UInt8);
    // (max - min) / (dim - 1): 0.5 / 1, 3 / 2, and 1 for the axis of one voxel.
    EXPECT_EQ(v.spacing(), Vec3f(0.5f, 1.5f, 1.f));
    EXPECT_EQ(v.value(1, 2, 0), 255.f);
}

TEST(Fld, WritesTheDocumentedHeader) {
    ScratchDir dir;
    std::string path = dir.file("w.fld");
    Volume v({2, 1, 3}, VoxelType::Int16, {0.5f, 1.f, 2.f});
    v.data<std::int16_t>()[5] = 258;
    write_fld(v, path, {});
    EXPECT_EQ(testing::read_file(path),
              "# AVS field file\nndim=3\ndim1=2\ndim2=1\ndim3=3\nnspace=3\nveclen=1\n"
              "data=short\nfield=uniform\nmin_ext=0 0 0\nmax_ext=0.5 0 4\n\f\f" +
                  le16({0, 0, 0, 0, 0, 258}));
}

TEST(Fld, RoundTripsEveryTypeItStores) {
    for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::Float32}) {
        SCOPED_TRACE(std::string(to_string(type)));
        ScratchDir dir;
        Volume original = known_volume(type, {0.1f, 0.7f, 3.3f});
        write_fld(original, dir.file("r.fld"), {});
        Volume back = read_fld(dir.file("r.fld"), {});
        EXPECT_EQ(back.type(), type);
        expect_same_voxels(back, original);
    }
}

TEST(Fld, WritesUint16AsShortWhenTheValuesFit) {
    ScratchDir dir;
    Volume original({4, 3, 2}, VoxelType::UInt16, {2.f, 1.f, 0.25f});
    for (std::size_t i = 0; i < original.voxel_count(); ++i)
        original.data<std::uint16_t>()[i] = std::uint16_t(i * 1424);  // up to 32752
    original.update_range();
    write_fld(original, dir.file("u.fld"), {});
    Volume back = read_fld(dir.file("u.fld"), {});
    EXPECT_EQ(back.type(), VoxelType::Int16);
    expect_same_voxels(back, original);  // the same bytes and values
}

TEST(Fld, RefusesUint16BeyondShortAndLeavesNoFile) {
    ScratchDir dir;
    std::string path = dir.file("u.fld");
    Volume v({2, 1, 1}, VoxelType::UInt16);
    v.data<std::uint16_t>()[1] = 40000;
    v.update_range();
    EXPECT_TRUE(
        names_file_and_problem(error_of([&] { write_fld(v, path, {}); }), path, "40000"));
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Fld, RefusesGzip) {
    ScratchDir dir;
    std::string path = dir.file("g.fld");
    WriteOptions gzip;
    gzip.gzip = true;
    EXPECT_TRUE(names_file_and_problem(
        error_of([&] { write_fld(known_volume(VoxelType::UInt8), path, gzip); }), path,
        "--gzip"));
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Fld, SniffsTheAvsCommentOrAnNdimLine) {
    EXPECT_TRUE(sniff_fld(bytes_of("# AVS field file\n"), 100));
    EXPECT_TRUE(sniff_fld(bytes_of("# made by hand\n  ndim = 3\n"), 100));
    EXPECT_FALSE(sniff_fld(bytes_of("ObjectType = Image\nNDims = 3\n"), 100));
    EXPECT_FALSE(sniff_fld(bytes_of("\x89PNG\r\n\x1a\n"), 100));
    EXPECT_FALSE(sniff_fld(bytes_of(""), 0));
}

// Each bad file gives one line that names it and says what is wrong.
struct BadField {
    const char* name;
    std::string contents;
    const char* problem;
};
// Test listings show the case's name rather than its bytes.
void PrintTo(const BadField& bad, std::ostream* out) { *out << bad.name; }

class FldBadInput : public ::testing::TestWithParam<BadField> {};

TEST_P(FldBadInput, IsOneLineNamingTheFile) {
    ScratchDir dir;
    std::string path = dir.file(std::string(GetParam().name) + ".fld");
    write_file(path, GetParam().contents);
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path); }), path,
                                       GetParam().problem));
}

std::string with(const std::string& from, const std::string& to) {
    std::string header = kShortHeader;
    header.replace(header.find(from), from.size(), to);
    return header;
}

INSTANTIATE_TEST_SUITE_P(
    Fld, FldBadInput,
    ::testing::Values(
        BadField{"truncated", field(kShortHeader, kShortData.substr(0, 23)), "truncated"},
        BadField{"too_long", field(kShortHeader, kShortData + "xx"), "the file has 26"},
        BadField{"zero_dim", field(with("dim2=2", "dim2=0"), kShortData),
                 "must all be positive"},
        BadField{"negative_dim", field(with("dim2=2", "dim2=-2"), kShortData),
                 "positive"},
        BadField{"huge_dim",
                 field(with("dim1=3", "dim1=99999999999999999999"), kShortData),
                 "dim1 '99999999999999999999' must be one integer"},
        BadField{"overflow",
                 field(with("dim1=3\ndim2=2\ndim3=2",
                            "dim1=4294967296\n"
                            "dim2=4294967296\ndim3=2"),
                       kShortData),
                 "overflow"},
        BadField{"bad_dim", field(with("dim3=2", "dim3=2x"), kShortData), "dim3 '2x'"},
        BadField{"no_dim", field(with("dim3=2\n", ""), kShortData), "no 'dim3=' line"},
        BadField{"unknown_type", field(with("data=short", "data=double"), kShortData),
                 "data='double' is not supported"},
        BadField{"unsigned", field(with("data=short", "data=unsigned short"), kShortData),
                 "not supported"},
        BadField{"ndim2", field(with("ndim=3", "ndim=2"), kShortData), "ndim='2'"},
        BadField{"veclen3", field(with("veclen=1", "veclen=3"), kShortData),
                 "veclen='3'"},
        BadField{"rectilinear",
                 field(with("field=uniform", "field=rectilinear"), kShortData),
                 "field='rectilinear'"},
        BadField{"external",
                 field(kShortHeader + "variable 1 file=data.bin filetype=binary\n", ""),
                 "external data"},
        BadField{"flat_extent",
                 field(kShortHeader + "min_ext=0 0 0\nmax_ext=1 0 1\n", kShortData),
                 "spacing 0"},
        BadField{"no_form_feeds", "# AVS field file\nndim=3\ndim1=3\n", "two form feeds"},
        BadField{"empty", "", "empty file"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Fld, RefusesAVolumeOverTheMemoryBudget) {
    ScratchDir dir;
    std::string path = dir.file("v.fld");
    write_file(path, field(kShortHeader, kShortData));
    ReadOptions options;
    options.max_memory = 23;  // the volume needs 24 bytes
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path, options); }),
                                       path, "memory budget"));
}

}  // namespace
}  // namespace volvis::io
