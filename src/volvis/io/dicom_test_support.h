// Shared by the tests of the DICOM reader and of `volvis info` on DICOM folders: writing
// small CT series with GDCM (not with the code under test).
#pragma once

#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageWriter.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "test_support.h"

namespace volvis::testing::dicom {

inline constexpr int kColumns = 3, kRows = 2;

inline void set_string(gdcm::DataSet& ds, gdcm::Tag tag, gdcm::VR vr, std::string value) {
    if (value.size() % 2) value += vr == gdcm::VR::UI ? '\0' : ' ';
    gdcm::DataElement element(tag);
    element.SetVR(vr);
    element.SetByteValue(value.data(), std::uint32_t(value.size()));
    ds.Replace(element);
}

// One CT slice of a coronal series: rows run along -z, so the slice normal is +y and the
// slices are ordered by the y of their position.
struct SliceSpec {
    std::string series = "1.2.826.0.1.3680043.9.7777.1";
    std::string description = "Head";
    double y = 0.0;
    gdcm::PixelFormat format = gdcm::PixelFormat::INT16;
    double slope = 1.0, intercept = 0.0;
    int columns = kColumns, rows = kRows;
    gdcm::TransferSyntax syntax = gdcm::TransferSyntax::ExplicitVRLittleEndian;
};

template <typename T>
void write_slice(const std::string& path, const SliceSpec& spec,
                 const std::vector<T>& pixels) {
    gdcm::ImageWriter writer;
    gdcm::Image& image = writer.GetImage();
    image.SetNumberOfDimensions(2);
    image.SetDimension(0, unsigned(spec.columns));
    image.SetDimension(1, unsigned(spec.rows));
    image.SetPixelFormat(spec.format);
    image.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    image.SetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
    const double origin[3] = {-20.0, spec.y, 30.0}, cosines[6] = {1, 0, 0, 0, 0, -1};
    image.SetOrigin(origin);
    image.SetDirectionCosines(cosines);
    image.SetSpacing(0, 0.7);  // between columns
    image.SetSpacing(1, 0.5);  // between rows
    image.SetSlope(spec.slope);
    image.SetIntercept(spec.intercept);
    gdcm::DataElement data(gdcm::Tag(0x7fe0, 0x0010));
    data.SetByteValue(reinterpret_cast<const char*>(pixels.data()),
                      std::uint32_t(pixels.size() * sizeof(T)));
    image.SetDataElement(data);

    gdcm::DataSet& ds = writer.GetFile().GetDataSet();
    set_string(ds, gdcm::Tag(0x0008, 0x0016), gdcm::VR::UI, "1.2.840.10008.5.1.4.1.1.2");
    set_string(ds, gdcm::Tag(0x0020, 0x000e), gdcm::VR::UI, spec.series);
    set_string(ds, gdcm::Tag(0x0008, 0x103e), gdcm::VR::LO, spec.description);
    if (spec.syntax != gdcm::TransferSyntax::ExplicitVRLittleEndian) {
        gdcm::ImageChangeTransferSyntax change;
        change.SetTransferSyntax(spec.syntax);
        change.SetInput(image);
        ASSERT_TRUE(change.Change()) << spec.syntax;
        writer.SetImage(change.GetOutput());
    }
    writer.SetFileName(path.c_str());
    ASSERT_TRUE(writer.Write()) << path;
}

// The stored value of pixel (x, y) of slice k.
inline std::int16_t stored_value(int k, int x, int y) {
    return std::int16_t(100 * k + 10 * y + x);
}

inline std::vector<std::int16_t> slice_pixels(int k, int columns = kColumns,
                                              int rows = kRows) {
    std::vector<std::int16_t> pixels;
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < columns; ++x) pixels.push_back(stored_value(k, x, y));
    return pixels;
}

// Slice k at y = 10 + 2.5 k, written to file names in an order unrelated to k.
inline void write_series(const ScratchDir& dir, SliceSpec spec, int slices = 4) {
    const char* names[] = {"c.dcm", "a.dcm", "d.dcm", "b.dcm", "e.dcm"};
    for (int k = 0; k < slices; ++k) {
        spec.y = 10.0 + 2.5 * k;
        write_slice(dir.file(names[k]), spec, slice_pixels(k, spec.columns, spec.rows));
    }
}

}  // namespace volvis::testing::dicom
