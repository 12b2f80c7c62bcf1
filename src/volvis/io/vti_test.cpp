#include "volvis/io/vti.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "nrrd_mha_test_support.h"
#include "reader_test_support.h"
#include "test_support.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {
namespace {

using testing::bytes_of;
using testing::problem_of;
using testing::ScratchDir;

// The voxels of the 3x2x1 test images: 1 2 3 250 5 6.
const std::string kVoxels("\x01\x02\x03\xfa\x05\x06", 6);

struct VtiSpec {
    std::string file_attributes = R"(byte_order="LittleEndian")";
    std::string extent = "0 2 0 1 4 4";
    std::string array = R"(type="UInt8" Name="v" format="appended" offset="0")";
    std::string content;   // inside the DataArray; empty: <DataArray/>
    std::string appended;  // after the '_'; empty: no AppendedData
    std::string appended_encoding = "raw";
    std::string pieces = "1";  // "2": two pieces
};

// A .vti after VTK's file format documentation.
std::string vti_file(const VtiSpec& s) {
    std::string piece = "<Piece Extent=\"" + s.extent + "\"><PointData Scalars=\"v\">" +
                        "<DataArray " + s.array +
                        (s.content.empty() ? "/>" : ">" + s.content + "</DataArray>") +
                        "</PointData><CellData></CellData></Piece>\n";
    std::string text =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" " +
        s.file_attributes + ">\n<ImageData WholeExtent=\"" + s.extent +
        "\" Origin=\"1 2 3\" Spacing=\"0.5 2 -3\" "
        "Direction=\"1 0 0 0 1 0 0 0 1\">\n" +
        piece + (s.pieces == "2" ? piece : "") + "</ImageData>\n";
    if (!s.appended.empty())
        text += "<AppendedData encoding=\"" + s.appended_encoding + "\">\n _" +
                s.appended + "\n</AppendedData>\n";
    return text + "</VTKFile>\n";
}

// A zlib block table of UInt32 words and the blocks of `data`, `block` bytes each.
std::string zlib_blocks(const std::string& data, std::size_t block, bool big = false) {
    std::string table, blocks;
    std::size_t count = (data.size() + block - 1) / block;
    table = bytes_of(std::uint32_t(count), big) + bytes_of(std::uint32_t(block), big) +
            bytes_of(std::uint32_t(data.size() % block), big);
    for (std::size_t at = 0; at < data.size(); at += block) {
        std::string compressed = testing::zlib_compress(data.substr(at, block), false);
        table += bytes_of(std::uint32_t(compressed.size()), big);
        blocks += compressed;
    }
    return table + blocks;
}

void expect_test_voxels(const std::string& path) {
    SCOPED_TRACE(path);
    FileList files;
    Volume v = read_volume(path, {}, &files);
    EXPECT_EQ(files, FileList{path});
    ASSERT_EQ(v.type(), VoxelType::UInt8);
    ASSERT_EQ(v.dims(), (Vec3i{3, 2, 1}));
    EXPECT_EQ(v.spacing(), (Vec3f{0.5f, 2.f, 3.f}));
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(v.bytes().data()), 6), kVoxels);
}

TEST(Vti, ReadsEveryEncodingOfTheData) {
    ScratchDir dir;
    auto inline_array = [](const std::string& format) {
        return R"(type="UInt8" Name="v" format=")" + format + "\"";
    };
    VtiSpec ascii;
    ascii.array = inline_array("ascii");
    ascii.content = "\n 1 2 3\n 250 5 6\n";
    VtiSpec base64 = ascii;  // the UInt32 header 6, then the voxels: one base64 text
    base64.array = inline_array("binary");
    base64.content = "BgAAAAECA/oFBg==";
    VtiSpec split = base64;  // header and data encoded apart, as VTK does
    split.content = "BgAAAA==AQID+gUG";
    VtiSpec raw;
    raw.file_attributes = R"(byte_order="BigEndian" header_type="UInt64")";
    raw.appended = "junk" + bytes_of(std::uint64_t(6), true) + kVoxels;
    raw.array = R"(type="UInt8" Name="v" format="appended" offset="4")";
    VtiSpec appended64;
    appended64.appended = "BgAAAAECA/oFBg==";
    appended64.appended_encoding = "base64";
    VtiSpec zlib;  // two blocks of 4 bytes, the last partial
    zlib.file_attributes = R"(compressor="vtkZLibDataCompressor")";
    zlib.appended = zlib_blocks(kVoxels, 4);
    VtiSpec whole_blocks = zlib;  // three full blocks: the partial size is 0
    whole_blocks.appended = zlib_blocks(kVoxels, 2);
    int n = 0;
    for (const VtiSpec* s :
         {&ascii, &base64, &split, &raw, &appended64, &zlib, &whole_blocks}) {
        std::string path = dir.file("image" + std::to_string(n++) + ".vti");
        testing::write_file(path, vti_file(*s));
        expect_test_voxels(path);
    }
}

TEST(Vti, PicksTheNamedScalarsAndConvertsOtherTypesToFloat) {
    ScratchDir dir;
    VtiSpec s;
    std::string doubles;
    for (int i = 0; i < 6; ++i) doubles += bytes_of(i * 0.5 - 1.0, true);
    s.file_attributes = R"(byte_order="BigEndian" compressor="vtkZLibDataCompressor")";
    s.array = R"(type="Int32" Name="other" format="ascii">9 9 9 9 9 9</DataArray>)"
              R"(<DataArray type="Float64" Name="v" format="appended" offset="0")";
    s.appended = zlib_blocks(doubles, 16, true);
    testing::write_file(dir.file("two.vti"), vti_file(s));
    Volume v = read_volume(dir.file("two.vti"));
    ASSERT_EQ(v.type(), VoxelType::Float32);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(v.value(i % 3, i / 3, 0), float(i * 0.5 - 1.0));
}

TEST(Vti, WritesRawAndZlibAppendedData) {
    ScratchDir dir;
    Volume volume({3, 2, 1}, VoxelType::UInt8, {0.5f, 2.f, 3.f});
    std::memcpy(volume.bytes().data(), kVoxels.data(), 6);
    write_volume(volume, dir.file("raw.vti"));
    std::string raw = testing::read_file(dir.file("raw.vti"));
    EXPECT_NE(raw.find(R"(WholeExtent="0 2 0 1 0 0")"), std::string::npos) << raw;
    EXPECT_NE(raw.find("_" + bytes_of(std::uint64_t(6), false) + kVoxels + "\n"),
              std::string::npos);
    WriteOptions zlib;
    zlib.gzip = true;
    write_volume(volume, dir.file("zlib.vti"), zlib);
    std::string compressed = testing::read_file(dir.file("zlib.vti"));
    std::string deflated = testing::zlib_compress(kVoxels, false);
    // One block of 32768 bytes whose last (only) part holds 6.
    EXPECT_NE(compressed.find(R"(compressor="vtkZLibDataCompressor")"),
              std::string::npos);
    EXPECT_NE(compressed.find("_" + bytes_of(std::uint64_t(1), false) +
                              bytes_of(std::uint64_t(32768), false) +
                              bytes_of(std::uint64_t(6), false)),
              std::string::npos);
}

TEST(Vti, BadFilesAreRefused) {
    ScratchDir dir;
    std::string path = dir.file("bad.vti");
    auto problem = [&](const VtiSpec& s) {
        testing::write_file(path, vti_file(s));
        return problem_of(path);
    };
    VtiSpec good;
    good.appended = bytes_of(std::uint32_t(6), false) + kVoxels;
    VtiSpec s = good;
    s.file_attributes = R"(compressor="vtkLZ4DataCompressor")";
    EXPECT_EQ(
        problem(s),
        "compressor 'vtkLZ4DataCompressor' is not read (only vtkZLibDataCompressor)");
    s = good;
    s.pieces = "2";
    EXPECT_EQ(problem(s), "holds more than one Piece; only one is read");
    s = good;
    s.array += R"( NumberOfComponents="3")";
    EXPECT_EQ(problem(s), "DataArray of '3' components is not read (only 1)");
    s = good;
    s.array = R"(type="Float16" Name="v" format="appended" offset="0")";
    EXPECT_EQ(problem(s),
              "DataArray type 'Float16' is not read (Int8 to UInt64, Float32, Float64)");
    s = good;
    s.appended = bytes_of(std::uint32_t(5), false) + kVoxels;
    EXPECT_EQ(problem(s), "DataArray holds 5 bytes, its extent needs 6");
    s = good;
    std::string cut = vti_file(s);  // ends two bytes into the voxels
    testing::write_file(path, cut.substr(0, cut.find(" _") + 2 + 4 + 2));
    EXPECT_EQ(problem_of(path), "truncated: expected 6 bytes of voxel data, found 2");
    s = good;
    s.array = R"(type="UInt8" Name="v" format="appended" offset="900")";
    EXPECT_EQ(problem(s), "offset 900 lies beyond the file");
    s = good;
    s.file_attributes = R"(compressor="vtkZLibDataCompressor")";
    s.appended = zlib_blocks(kVoxels, 4);
    s.appended[s.appended.size() - 3] ^= 0x55;  // inside the last block
    EXPECT_EQ(problem(s), "compressed block 2 of 2 is corrupt or short");
    s.appended = zlib_blocks(kVoxels + "x", 4);
    EXPECT_EQ(problem(s),
              "compressed blocks (2 of 4 bytes, the last 3) do not hold the 6 "
              "bytes its extent needs");
    s.appended = zlib_blocks(kVoxels, 4);
    cut = vti_file(s);
    testing::write_file(path,
                        cut.substr(0, cut.find(" _") + 2 + 20));  // 20 bytes of table
    EXPECT_EQ(problem_of(path).rfind("truncated: compressed blocks of ", 0), 0u);
    s = good;
    s.appended = "@@@@";
    s.appended_encoding = "base64";
    EXPECT_EQ(problem(s), "binary data is not base64");
    s.appended = "BgAAAAECA/oFB";
    EXPECT_EQ(problem(s), "truncated base64 data");
    s = good;
    s.extent = "0 2 0 1";
    EXPECT_EQ(problem(s), "WholeExtent '0 2 0 1' must be 6 integers");
    testing::write_file(path,
                        "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 1 0 "
                        "1\"><Piece Extent=\"0 1 0 1 0 1\"><CellData/>");
    EXPECT_EQ(problem_of(path), "no DataArray in the PointData of the Piece");
    testing::write_file(path, "<VTKFile type=\"PolyData\">");
    EXPECT_EQ(problem_of(path), "VTKFile type 'PolyData' is not read (only ImageData)");
    testing::write_file(path, "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1");
    EXPECT_EQ(problem_of(path), "truncated XML: <ImageData> does not end");
}

TEST(Vti, AVolumeOverTheMemoryBudgetIsRefused) {
    ScratchDir dir;
    VtiSpec s;
    s.extent = "0 15 0 15 0 15";
    s.appended = bytes_of(std::uint32_t(4096), false) + std::string(4096, '\4');
    testing::write_file(dir.file("big.vti"), vti_file(s));
    testing::expect_budget_honoured(dir.file("big.vti"), 4096);
}

}  // namespace
}  // namespace volvis::io
