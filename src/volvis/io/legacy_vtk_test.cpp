#include "volvis/io/legacy_vtk.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "reader_test_support.h"
#include "test_support.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {
namespace {

using testing::bytes_of;
using testing::problem_of;
using testing::ScratchDir;

const std::string kHead = "# vtk DataFile Version 3.0\nhand made\n";

std::string structured_points(const std::string& encoding, const std::string& scalars) {
    return kHead + encoding +
           "\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 2\nASPECT_RATIO 0.5 1 4\n"
           "ORIGIN -1 0 2.5\nPOINT_DATA 12\n" +
           scalars;
}

TEST(LegacyVtk, ReadsAsciiAndBigEndianBinaryScalars) {
    ScratchDir dir;
    std::string ascii_values, binary_values;
    for (int i = 0; i < 12; ++i) {
        ascii_values += std::to_string(i * 1000 - 3000) + (i % 5 == 4 ? "\n" : " ");
        binary_values += bytes_of(std::int16_t(i * 1000 - 3000), true);
    }
    testing::write_file(
        dir.file("ascii.vtk"),
        structured_points(
            "ASCII", "SCALARS s short 1\nLOOKUP_TABLE default\n" + ascii_values + "\n"));
    testing::write_file(
        dir.file("binary.vtk"),
        structured_points("BINARY", "SCALARS s short\nLOOKUP_TABLE default\n" +
                                        binary_values + "\nCELL_DATA 2\nMETADATA\n"));
    for (const char* name : {"ascii.vtk", "binary.vtk"}) {
        SCOPED_TRACE(name);
        FileList files;
        Volume v = read_volume(dir.file(name), {}, &files);
        EXPECT_EQ(files, FileList{dir.file(name)});
        ASSERT_EQ(v.type(), VoxelType::Int16);
        ASSERT_EQ(v.dims(), (Vec3i{3, 2, 2}));
        EXPECT_EQ(v.spacing(), (Vec3f{0.5f, 1.f, 4.f}));
        for (int i = 0; i < 12; ++i)
            EXPECT_EQ(v.value(i % 3, i / 3 % 2, i / 6), float(i * 1000 - 3000));
    }
}

TEST(LegacyVtk, ColorScalarsAreBytesWrittenAsFractionsInAscii) {
    ScratchDir dir;
    testing::write_file(dir.file("colour.vtk"),
                        structured_points("ASCII",
                                          "COLOR_SCALARS c 1\n0 0.00392157 0.5 1 "
                                          "0.2 0.4\n0.6 0.8 0.1 0.3 0.7 0.9\n"));
    Volume v = read_volume(dir.file("colour.vtk"));
    ASSERT_EQ(v.type(), VoxelType::UInt8);
    EXPECT_EQ(v.value(0, 0, 0), 0.f);
    EXPECT_EQ(v.value(1, 0, 0), 1.f);
    EXPECT_EQ(v.value(2, 0, 0), 128.f);  // 127.5 to the nearest even
    EXPECT_EQ(v.value(0, 1, 0), 255.f);
}

TEST(LegacyVtk, DoubleBecomesFloat) {
    ScratchDir dir;
    std::string values;
    for (int i = 0; i < 12; ++i) values += bytes_of(i * 0.25 - 1.0, true);
    testing::write_file(
        dir.file("double.vtk"),
        structured_points("BINARY", "SCALARS d double\nLOOKUP_TABLE t\n" + values));
    Volume v = read_volume(dir.file("double.vtk"));
    ASSERT_EQ(v.type(), VoxelType::Float32);
    EXPECT_EQ(v.value(2, 1, 1), 1.75f);
}

TEST(LegacyVtk, WritesBinaryStructuredPoints) {
    ScratchDir dir;
    Volume volume({2, 1, 2}, VoxelType::UInt16, {0.5f, 2.f, 0.25f});
    for (std::size_t i = 0; i < 4; ++i)
        volume.data<std::uint16_t>()[i] = std::uint16_t(258 * i + 1);
    write_volume(volume, dir.file("out.vtk"));
    std::string values;
    for (int i = 0; i < 4; ++i) values += bytes_of(std::uint16_t(258 * i + 1), true);
    EXPECT_EQ(
        testing::read_file(dir.file("out.vtk")),
        "# vtk DataFile Version 3.0\nVolVis volume\nBINARY\nDATASET STRUCTURED_POINTS\n"
        "DIMENSIONS 2 1 2\nSPACING 0.5 2 0.25\nORIGIN 0 0 0\nPOINT_DATA 4\n"
        "SCALARS scalars unsigned_short 1\nLOOKUP_TABLE default\n" +
            values + "\n");
}

TEST(LegacyVtk, BadFilesAreRefused) {
    ScratchDir dir;
    std::string path = dir.file("bad.vtk");
    auto problem = [&](const std::string& text) {
        testing::write_file(path, text);
        return problem_of(path);
    };
    const std::string table = "\nLOOKUP_TABLE default\n";
    EXPECT_EQ(problem(kHead + "ASCII\nDATASET POLYDATA\nPOINTS 3 float\n"),
              "DATASET 'POLYDATA' is not read (only STRUCTURED_POINTS)");
    EXPECT_EQ(problem(kHead + "TEXT\n"), "encoding 'TEXT' must be ASCII or BINARY");
    EXPECT_EQ(problem(structured_points("ASCII", "SCALARS s bit" + table)),
              "SCALARS type 'bit' is not read (types read: unsigned_char, char, short, "
              "unsigned_short, int, unsigned_int, vtktypeint64, vtktypeuint64, float, "
              "double)");
    EXPECT_EQ(problem(structured_points("ASCII", "SCALARS s float 3" + table)),
              "SCALARS with '3' components are not read (only 1)");
    EXPECT_EQ(problem(structured_points("ASCII", "VECTORS v float\n")),
              "'VECTORS' is not read (only the SCALARS of POINT_DATA)");
    EXPECT_EQ(problem(structured_points("ASCII", "SCALARS s float" + table + "1 2 x")),
              "value 'x' is not a number");
    EXPECT_EQ(
        problem(structured_points("ASCII", "SCALARS s unsigned_char" + table + "1 300")),
        "value '300' lies outside the range of uint8");
    EXPECT_EQ(problem(structured_points("ASCII", "SCALARS s float" + table + "1 2 3")),
              "truncated: 3 of 12 values found");
    EXPECT_EQ(problem(structured_points("BINARY", "SCALARS s float" + table + "1234")),
              "truncated: expected 48 bytes of voxel data, found 4");
    EXPECT_EQ(problem(kHead +
                      "ASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 2\n"
                      "POINT_DATA 10\nSCALARS s float" +
                      table),
              "POINT_DATA 10 is not the 3x2x2 points of DIMENSIONS");
    EXPECT_EQ(problem(kHead + "ASCII\nDATASET STRUCTURED_POINTS\nPOINT_DATA 10\n"),
              "header has no POINT_DATA SCALARS");
    EXPECT_EQ(problem("# vtk DataFile Version 3.0\n"), "truncated header");
}

TEST(LegacyVtk, AVolumeOverTheMemoryBudgetIsRefused) {
    ScratchDir dir;
    testing::write_file(dir.file("big.vtk"),
                        kHead +
                            "BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 16 16 16\n"
                            "POINT_DATA 4096\nSCALARS s unsigned_char\nLOOKUP_TABLE a\n" +
                            std::string(4096, '\3'));
    testing::expect_budget_honoured(dir.file("big.vtk"), 4096);
}

}  // namespace
}  // namespace volvis::io
