#include "volvis/io/dicom.h"

#include <gdcmImageWriter.h>
#include <gdcmReader.h>
#include <gdcmWriter.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "test_support.h"
#include "volvis/io/dicom_test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;
using namespace testing::dicom;

void expect_error(const std::string& path, const ReadOptions& options,
                  const std::string& part) {
    try {
        read_dicom(path, options);
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_NE(message.find(part), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(Dicom, SortsByPositionAlongTheNormalAndRescales) {
    ScratchDir dir;
    SliceSpec spec;
    spec.slope = 2.0;
    spec.intercept = -1024.0;
    write_series(dir, spec);
    Volume v = read_volume(dir.path().string());
    ASSERT_EQ(v.dims(), (Vec3i{kColumns, kRows, 4}));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    EXPECT_FLOAT_EQ(v.spacing().x, 0.7f);
    EXPECT_FLOAT_EQ(v.spacing().y, 0.5f);
    EXPECT_FLOAT_EQ(v.spacing().z, 2.5f);
    for (int k = 0; k < 4; ++k)
        for (int y = 0; y < kRows; ++y)
            for (int x = 0; x < kColumns; ++x)
                EXPECT_EQ(v.value(x, y, k), 2.0f * stored_value(k, x, y) - 1024.0f);
}

TEST(Dicom, PixelSpacingIsRowSpacingThenColumnSpacing) {
    // The spacing test above relies on the file saying "row\column" as the standard does.
    ScratchDir dir;
    write_slice(dir.file("one.dcm"), SliceSpec{}, slice_pixels(0));
    gdcm::Reader reader;
    reader.SetFileName(dir.file("one.dcm").c_str());
    ASSERT_TRUE(reader.Read());
    const gdcm::ByteValue* value = reader.GetFile()
                                       .GetDataSet()
                                       .GetDataElement(gdcm::Tag(0x0028, 0x0030))
                                       .GetByteValue();
    ASSERT_NE(value, nullptr);
    std::string text(value->GetPointer(), value->GetLength());
    std::size_t separator = text.find('\\');
    ASSERT_NE(separator, std::string::npos) << text;
    EXPECT_DOUBLE_EQ(std::stod(text.substr(0, separator)), 0.5) << text;
    EXPECT_DOUBLE_EQ(std::stod(text.substr(separator + 1)), 0.7) << text;
}

TEST(Dicom, OneFileOpensItsSeries) {
    ScratchDir dir;
    write_series(dir, SliceSpec{});
    Volume v = read_volume(dir.file("a.dcm"));  // found by the DICM preamble
    ASSERT_EQ(v.dims().z, 4);
    EXPECT_EQ(v.value(2, 1, 3), stored_value(3, 2, 1));
}

TEST(Dicom, ListsEveryFileOfTheSeries) {
    ScratchDir dir;
    write_series(dir, SliceSpec{});
    for (const std::string& path : {dir.path().string(), dir.file("a.dcm")}) {
        SCOPED_TRACE(path);
        FileList files;
        read_volume(path, {}, &files);
        std::sort(files.begin(), files.end());
        FileList series;
        for (const char* name : {"a.dcm", "b.dcm", "c.dcm", "d.dcm"})
            series.push_back(dir.file(name));
        EXPECT_EQ(files, series);
    }
}

TEST(Dicom, KeepsTheStoredTypeWithoutRescale) {
    struct Case {
        gdcm::PixelFormat format;
        VoxelType expected;
    };
    for (Case c : {Case{gdcm::PixelFormat::UINT8, VoxelType::UInt8},
                   Case{gdcm::PixelFormat::INT8, VoxelType::Int16},
                   Case{gdcm::PixelFormat::UINT16, VoxelType::UInt16},
                   Case{gdcm::PixelFormat::INT16, VoxelType::Int16}}) {
        ScratchDir dir;
        SliceSpec spec;
        spec.format = c.format;
        int bytes = c.format.GetBitsAllocated() / 8;
        // Values with the top bit set show whether signedness is kept.
        std::vector<std::uint8_t> pixels(std::size_t(kColumns * kRows * bytes), 0x05);
        pixels[std::size_t(bytes - 1)] = 0xf0;  // pixel 0's high byte (little endian)
        write_slice(dir.file("only.dcm"), spec, pixels);
        Volume v = read_volume(dir.file("only.dcm"));
        EXPECT_EQ(v.type(), c.expected) << c.format;
        bool is_signed = c.format.GetPixelRepresentation() == 1;
        float first = bytes == 1
                          ? (is_signed ? -16.f : 240.f)
                          : (is_signed ? float(std::int16_t(0xf005)) : float(0xf005));
        EXPECT_EQ(v.value(0, 0, 0), first) << c.format;
        EXPECT_EQ(v.value(1, 0, 0), bytes == 1 ? 5.f : float(0x0505)) << c.format;
    }
}

TEST(Dicom, FractionalOrWideRescaleGivesFloat) {
    ScratchDir fractional, wide;
    SliceSpec spec;
    spec.slope = 0.25;
    write_series(fractional, spec, 2);
    Volume v = read_volume(fractional.path().string());
    EXPECT_EQ(v.type(), VoxelType::Float32);
    EXPECT_FLOAT_EQ(v.value(1, 1, 1), 0.25f * stored_value(1, 1, 1));

    spec = SliceSpec{};
    spec.format = gdcm::PixelFormat::UINT16;
    spec.intercept = -1024.0;
    std::vector<std::uint16_t> pixels(kColumns * kRows, 60000);
    write_slice(wide.file("x.dcm"), spec, pixels);
    v = read_volume(wide.file("x.dcm"));
    EXPECT_EQ(v.type(), VoxelType::Float32);
    EXPECT_EQ(v.value(0, 0, 0), 60000.f - 1024.f);
}

TEST(Dicom, DecodesCompressedTransferSyntaxes) {
    for (gdcm::TransferSyntax::TSType syntax :
         {gdcm::TransferSyntax::RLELossless,
          gdcm::TransferSyntax::JPEGLosslessProcess14_1,
          gdcm::TransferSyntax::JPEGLSLossless, gdcm::TransferSyntax::JPEG2000Lossless}) {
        ScratchDir dir;
        SliceSpec spec;  // the JPEG-LS and JPEG 2000 encoders need more than a few pixels
        spec.columns = spec.rows = 32;
        spec.syntax = syntax;
        spec.format = gdcm::PixelFormat::UINT16;
        spec.intercept = -1000.0;
        write_series(dir, spec, 3);
        if (HasFatalFailure()) return;
        Volume v = read_volume(dir.path().string());
        ASSERT_EQ(v.dims().z, 3) << gdcm::TransferSyntax::GetTSString(syntax);
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(v.value(31, 30, k), stored_value(k, 31, 30) - 1000.f)
                << gdcm::TransferSyntax::GetTSString(syntax);
    }
}

TEST(Dicom, MixedSeriesNeedAChoice) {
    ScratchDir dir;
    write_series(dir, SliceSpec{}, 3);  // c, a, d
    SliceSpec scout;
    scout.series = "1.2.826.0.1.3680043.9.7777.2";
    scout.description = "Scout";
    for (int k = 0; k < 2; ++k) {
        scout.y = 5.0 * k;
        write_slice(dir.file(str_cat("s", k, ".dcm")), scout, slice_pixels(7 + k));
    }
    expect_error(dir.path().string(), {},
                 "2 DICOM series; choose one with --series UID: "
                 "1.2.826.0.1.3680043.9.7777.1 \"Head\" (3 files); "
                 "1.2.826.0.1.3680043.9.7777.2 \"Scout\" (2 files)");
    ReadOptions options;
    options.series = scout.series;
    Volume v = read_volume(dir.path().string(), options);
    ASSERT_EQ(v.dims().z, 2);
    EXPECT_FLOAT_EQ(v.spacing().z, 5.f);
    EXPECT_EQ(v.value(0, 0, 1), stored_value(8, 0, 0));
    EXPECT_EQ(read_volume(dir.file("s1.dcm")).dims().z, 2);  // a file picks its series
    options.series = "1.2.3";
    expect_error(dir.path().string(), options, "no DICOM series 1.2.3 here; found: ");
}

TEST(Dicom, RefusesBadInput) {
    {
        ScratchDir dir;
        expect_error(dir.path().string(), {}, "no DICOM images in this folder");
        testing::write_file(dir.file("notes.txt"), "not DICOM");
        expect_error(dir.path().string(), {}, "no DICOM images in this folder");
    }
    {
        ScratchDir dir;  // a slice cut short
        write_series(dir, SliceSpec{}, 3);
        std::filesystem::resize_file(dir.file("a.dcm"),
                                     std::filesystem::file_size(dir.file("a.dcm")) - 4);
        expect_error(dir.path().string(), {},
                     "a.dcm: truncated: element (7fe0,0010) at byte ");
    }
    {
        ScratchDir dir;  // a slice of another size
        write_series(dir, SliceSpec{}, 2);
        SliceSpec wider;
        wider.columns = 4;
        wider.y = 15.0;
        write_slice(dir.file("z.dcm"), wider, std::vector<std::int16_t>(8, 1));
        expect_error(dir.path().string(), {}, "z.dcm: slice is 4 x 2 x 1 INT16");
    }
    {
        // A file of three frames first in a series of single slices: the slices after
        // it cannot say where its frames go.
        ScratchDir dir;
        write_series(dir, SliceSpec{}, 2);
        SliceSpec first;
        first.y = 7.5;
        std::string file = dir.file("frames.dcm");
        write_slice(file, first, slice_pixels(0));
        gdcm::Reader reader;
        reader.SetFileName(file.c_str());
        ASSERT_TRUE(reader.Read());
        gdcm::DataSet& ds = reader.GetFile().GetDataSet();
        set_string(ds, gdcm::Tag(0x0028, 0x0008), gdcm::VR::IS, "3");
        const std::vector<std::int16_t> pixels(3 * kColumns * kRows, 7);
        gdcm::DataElement data(gdcm::Tag(0x7fe0, 0x0010));
        data.SetVR(gdcm::VR::OW);
        data.SetByteValue(reinterpret_cast<const char*>(pixels.data()),
                          std::uint32_t(pixels.size() * sizeof(std::int16_t)));
        ds.Replace(data);
        gdcm::Writer writer;
        writer.SetFile(reader.GetFile());
        writer.SetFileName(file.c_str());
        ASSERT_TRUE(writer.Write());
        expect_error(dir.path().string(), {},
                     "slice is 3 x 2 x 1 INT16, the series' first 3 x 2 x 3 INT16");
    }
    {
        ScratchDir dir;  // two slices at one position
        write_series(dir, SliceSpec{}, 2);
        SliceSpec twin;
        twin.y = 12.5;
        write_slice(dir.file("twin.dcm"), twin, slice_pixels(1));
        expect_error(dir.path().string(), {}, "lie at the same position 12.5 mm");
    }
    {
        ScratchDir dir;  // a gap where a slice is missing
        SliceSpec spec;
        for (double y : {0.0, 1.0, 3.0}) {
            spec.y = y;
            write_slice(dir.file(str_cat(y, ".dcm")), spec, slice_pixels(0));
        }
        expect_error(
            dir.path().string(), {},
            "uneven slice spacing: 1 mm between 0.dcm and 1.dcm, 1.5 mm on average");
    }
}

// GDCM writes a 3D image as an Enhanced CT file, whose spacing and rescale are in its
// Shared Functional Groups.
TEST(Dicom, ReadsAMultiFrameFileWithFunctionalGroups) {
    ScratchDir dir;
    constexpr int kFrames = 3;
    std::vector<std::int16_t> pixels;
    for (int k = 0; k < kFrames; ++k) {
        std::vector<std::int16_t> frame = slice_pixels(k);
        pixels.insert(pixels.end(), frame.begin(), frame.end());
    }
    gdcm::ImageWriter writer;
    gdcm::Image& image = writer.GetImage();
    image.SetNumberOfDimensions(3);
    image.SetDimension(0, kColumns);
    image.SetDimension(1, kRows);
    image.SetDimension(2, kFrames);
    image.SetPixelFormat(gdcm::PixelFormat::INT16);
    image.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    image.SetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
    const double spacing[3] = {0.7, 0.5, 2.5};
    image.SetSpacing(spacing);
    image.SetIntercept(-1024.0);
    image.SetSlope(2.0);
    gdcm::DataElement data(gdcm::Tag(0x7fe0, 0x0010));
    data.SetByteValue(reinterpret_cast<const char*>(pixels.data()),
                      std::uint32_t(pixels.size() * sizeof(std::int16_t)));
    image.SetDataElement(data);
    set_string(writer.GetFile().GetDataSet(), gdcm::Tag(0x0008, 0x0016), gdcm::VR::UI,
               "1.2.840.10008.5.1.4.1.1.2.1");  // Enhanced CT Image Storage
    writer.SetFileName(dir.file("frames.dcm").c_str());
    ASSERT_TRUE(writer.Write());
    Volume v = read_volume(dir.file("frames.dcm"));
    ASSERT_EQ(v.dims(), (Vec3i{kColumns, kRows, kFrames}));
    EXPECT_FLOAT_EQ(v.spacing().x, 0.7f);
    EXPECT_FLOAT_EQ(v.spacing().y, 0.5f);
    EXPECT_FLOAT_EQ(v.spacing().z, 2.5f);
    EXPECT_EQ(v.value(2, 1, 2), 2.f * stored_value(2, 2, 1) - 1024.f);
}

// GDCM's JPEG decoder stops the program on an assertion for this stream (libjpeg warns
// while reading its header); decoded in a child process, it only fails the read.
TEST(Dicom, ACorruptCompressedSliceIsAnErrorNotTheEndOfTheProgram) {
    ScratchDir dir;
    std::string slice = dir.file("slice.dcm");
    std::filesystem::copy_file(VOLVIS_SOURCE_DIR
                               "/fuzz/regressions/dicom-jpeg-stream-with-a-warning.dcm",
                               slice);
    expect_error(slice, {}, slice + ": cannot decode the compressed pixel data");
}

// An RLE slice whose Rows and Columns claim 65535 x 65535 16-bit pixels (8 GiB) over the
// 32 x 32 pixels its compressed stream holds.
std::string write_slice_claiming_8_gib(const ScratchDir& dir) {
    SliceSpec spec;
    spec.columns = spec.rows = 32;
    spec.syntax = gdcm::TransferSyntax::RLELossless;
    std::string file = dir.file("claims.dcm");
    write_slice(file, spec, slice_pixels(0, 32, 32));
    gdcm::Reader reader;
    reader.SetFileName(file.c_str());
    EXPECT_TRUE(reader.Read());
    gdcm::DataSet& ds = reader.GetFile().GetDataSet();
    for (gdcm::Tag tag : {gdcm::Tag(0x0028, 0x0010), gdcm::Tag(0x0028, 0x0011)}) {
        gdcm::DataElement element = ds.GetDataElement(tag);
        const std::uint16_t claimed = 65535;
        element.SetByteValue(reinterpret_cast<const char*>(&claimed), 2);
        ds.Replace(element);
    }
    gdcm::Writer writer;
    writer.SetFile(reader.GetFile());
    writer.SetFileName(file.c_str());
    EXPECT_TRUE(writer.Write());
    return file;
}

// Compressed pixel data has no length to check a header's size against: the budget is
// checked before anything is decoded or allocated.
TEST(Dicom, AClaimedSizeOverTheBudgetIsRefusedBeforeDecoding) {
    ScratchDir dir;
    std::string file = write_slice_claiming_8_gib(dir);
    ReadOptions options;
    options.max_memory = std::uint64_t(64) << 20;
    expect_error(file, options,
                 file + ": volume needs 8589672450 bytes, more than the memory budget");
}

// Within the budget, the claimed size is taken only once the pixels have decoded: the
// corrupt slice fails without the 8 GiB.
TEST(Dicom, ACorruptSliceFailsWithoutTakingTheMemoryItsHeaderClaims) {
    ScratchDir dir;
    std::string file = write_slice_claiming_8_gib(dir);
    ReadOptions options;
    options.max_memory = std::uint64_t(9) << 30;
    rusage before{}, after{};
    ::getrusage(RUSAGE_SELF, &before);
    expect_error(file, options, file + ": cannot decode the compressed pixel data");
    ::getrusage(RUSAGE_SELF, &after);
    EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 256 * 1024)  // kilobytes
        << "peak resident memory grew by " << (after.ru_maxrss - before.ru_maxrss)
        << " KiB";
}

// A slice cut short anywhere is refused with an Error. GDCM stops the program on an
// assertion for many such cuts, so this also checks that none of them reaches it.
TEST(Dicom, RefusesASliceCutAnywhere) {
    for (gdcm::TransferSyntax::TSType syntax :
         {gdcm::TransferSyntax::ExplicitVRLittleEndian,
          gdcm::TransferSyntax::ImplicitVRLittleEndian,
          gdcm::TransferSyntax::RLELossless}) {
        SCOPED_TRACE(gdcm::TransferSyntax::GetTSString(syntax));
        ScratchDir dir;
        SliceSpec spec;
        spec.syntax = syntax;
        write_slice(dir.file("whole.dcm"), spec, slice_pixels(0));
        if (HasFatalFailure()) return;
        std::string bytes = testing::read_file(dir.file("whole.dcm"));
        EXPECT_EQ(read_volume(dir.file("whole.dcm")).value(2, 1, 0),
                  stored_value(0, 2, 1));
        ScratchDir cut_dir;
        std::string cut = cut_dir.file("cut.dcm");
        for (std::size_t size = 0; size < bytes.size(); ++size) {
            testing::write_file(cut, bytes.substr(0, size));
            EXPECT_THROW(read_volume(cut), Error) << "cut to " << size << " bytes";
        }
    }
}

TEST(Dicom, FolderDispatchNamesTheFolderReaders) {
    ScratchDir dir;
    try {
        read_volume(dir.path().string());
        ADD_FAILURE() << "no error for an empty folder";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("folder holds no volume"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("DICOM series"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace volvis::io
