// The orientation each reader takes from its header, and what the writers make of it:
// files written by the NIfTI library and GDCM, and NRRD and MetaImage headers as their
// specifications (and ITK) write them.
#include <gtest/gtest.h>
#include <nifti2_io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "dicom_test_support.h"
#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::read_file;
using testing::ScratchDir;
using testing::write_file;

void expect_near(Vec3d actual, Vec3d expected, double tolerance, const char* what) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(actual[c], expected[c], tolerance) << what << " component " << c;
}

void expect_orientation(const Volume& volume, const Orientation& expected,
                        double tolerance = 1e-6) {
    ASSERT_TRUE(volume.orientation());
    const Orientation& o = *volume.orientation();
    EXPECT_EQ(o.patient, expected.patient);
    expect_near(o.origin, expected.origin, tolerance, "origin");
    for (int a = 0; a < 3; ++a)
        expect_near(o.axes[std::size_t(a)], expected.axes[std::size_t(a)], tolerance,
                    "axis");
}

// An int16 volume of 4 x 3 x 2 voxels, voxel i holding i - 7, whose i axis points
// anterior, j left and k superior ("ALS"), at (-10.5, 20.25, 30) in LPS.
Volume oriented_volume() {
    Volume v({4, 3, 2}, VoxelType::Int16, {0.5f, 0.75f, 2.f});
    for (std::size_t i = 0; i < v.voxel_count(); ++i)
        v.data<std::int16_t>()[i] = std::int16_t(int(i) - 7);
    v.update_range();
    Orientation o;
    o.axes = {{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};
    o.origin = {-10.5, 20.25, 30};
    v.set_orientation(o);
    return v;
}

std::string int16_voxels() {
    std::string bytes;
    for (int i = 0; i < 24; ++i) {
        std::int16_t v = std::int16_t(i - 7);
        bytes.append(reinterpret_cast<const char*>(&v), 2);
    }
    return bytes;
}

void expect_same_voxels(const Volume& a, const Volume& b) {
    ASSERT_EQ(a.dims(), b.dims());
    ASSERT_EQ(a.type(), b.type());
    EXPECT_TRUE(std::equal(a.bytes().begin(), a.bytes().end(), b.bytes().begin()));
}

// --- NRRD -------------------------------------------------------------------------

TEST(NrrdOrientation, ReadsARasSpaceAsLps) {
    ScratchDir dir;
    std::string path = dir.file("ras.nrrd");
    write_file(path,
               "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\n"
               "space: right-anterior-superior\n"
               "space directions: (0,0.5,0) (-0.75,0,0) (0,0,2)\n"
               "space origin: (10.5,-20.25,30)\nendian: little\nencoding: raw\n\n" +
                   int16_voxels());
    Volume v = read_volume(path);
    EXPECT_EQ(v.spacing(), (Vec3f{0.5f, 0.75f, 2.f}));
    expect_orientation(v, *oriented_volume().orientation());
    EXPECT_EQ(anatomical_code(v.orientation()->axes), "ALS");
}

TEST(NrrdOrientation, ScannerSpaceHasNoAnatomy) {
    ScratchDir dir;
    std::string path = dir.file("scanner.nrrd");
    write_file(path,
               "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nspace: scanner-xyz\n"
               "space directions: (2,0,0) (0,2,0) (0,0,2)\nendian: little\n"
               "encoding: raw\n\n" +
                   int16_voxels());
    Volume v = read_volume(path);
    ASSERT_TRUE(v.orientation());
    EXPECT_FALSE(v.has_patient_coordinates());
    expect_near(v.orientation()->origin, {0, 0, 0}, 0, "origin");
}

TEST(NrrdOrientation, SpacingsAloneGiveNone) {
    ScratchDir dir;
    std::string path = dir.file("plain.nrrd");
    write_file(path,
               "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nspacings: 1 1 1\n"
               "endian: little\nencoding: raw\n\n" +
                   int16_voxels());
    EXPECT_FALSE(read_volume(path).orientation());
}

TEST(NrrdOrientation, WritesSpaceDirectionsAndOriginPerTheSpecification) {
    ScratchDir dir;
    std::string path = dir.file("out.nrrd");
    write_volume(oriented_volume(), path);
    std::string text = read_file(path);
    std::string header = text.substr(0, text.find("\n\n") + 1);
    EXPECT_NE(header.find("\nspace: left-posterior-superior\n"), std::string::npos)
        << header;
    EXPECT_NE(header.find("\nspace directions: (0,-0.5,0) (0.75,0,0) (0,0,2)\n"),
              std::string::npos)
        << header;
    EXPECT_NE(header.find("\nspace origin: (-10.5,20.25,30)\n"), std::string::npos)
        << header;
    // The specification allows "spacings" or "space directions" on an axis, not both.
    EXPECT_EQ(header.find("spacings"), std::string::npos) << header;
}

TEST(NrrdOrientation, RoundTripKeepsAnObliqueOrientation) {
    ScratchDir dir;
    Volume v = oriented_volume();
    Orientation o;
    const double a = 0.4, b = 0.25;
    o.axes = {{{std::cos(a), std::sin(a), 0},
               {-std::sin(a) * std::cos(b), std::cos(a) * std::cos(b), std::sin(b)},
               {std::sin(a) * std::sin(b), -std::cos(a) * std::sin(b), std::cos(b)}}};
    o.origin = {-101.3, 17.77, 3.1e-3};
    v.set_orientation(o);
    for (const char* name : {"round.nrrd", "round.nhdr"}) {
        write_volume(v, dir.file(name));
        Volume back = read_volume(dir.file(name));
        expect_orientation(back, o, 1e-6);
        expect_same_voxels(back, v);
    }
}

// --- MetaImage ------------------------------------------------------------------

const char* kItkHeader =
    "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
    "CompressedData = False\nTransformMatrix = 0 -1 0 1 0 0 0 0 1\n"
    "Offset = -10.5 20.25 30\nCenterOfRotation = 0 0 0\nAnatomicalOrientation = PRI\n"
    "ElementSpacing = 0.5 0.75 2\nDimSize = 4 3 2\nElementType = MET_SHORT\n"
    "ElementDataFile = LOCAL\n";

TEST(MetaImageOrientation, ReadsTransformMatrixAndOffsetAsItkWritesThem) {
    ScratchDir dir;
    std::string path = dir.file("itk.mha");
    write_file(path, kItkHeader + int16_voxels());
    Volume v = read_volume(path);
    expect_orientation(v, *oriented_volume().orientation());
    expect_same_voxels(v, oriented_volume());
}

TEST(MetaImageOrientation, AnatomicalOrientationNamesTheSidesAxesComeFrom) {
    ScratchDir dir;
    std::string path = dir.file("code.mha");
    // ITK writes RAI for the identity: i runs from right to left, and so on.
    write_file(path,
               "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n"
               "AnatomicalOrientation = LPS\nElementDataFile = LOCAL\n" +
                   int16_voxels());
    Orientation expected;
    expected.axes = {{{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
    expect_orientation(read_volume(path), expected);

    write_file(path,
               "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n"
               "AnatomicalOrientation = ???\nElementDataFile = LOCAL\n" +
                   int16_voxels());
    EXPECT_FALSE(read_volume(path).has_patient_coordinates());
}

TEST(MetaImageOrientation, WritesWhatItkWrites) {
    ScratchDir dir;
    std::string path = dir.file("out.mhd");
    write_volume(oriented_volume(), path);
    std::string header = read_file(path);
    for (const char* line :
         {"\nTransformMatrix = 0 -1 0 1 0 0 0 0 1\n", "\nOffset = -10.5 20.25 30\n",
          "\nAnatomicalOrientation = PRI\n"})
        EXPECT_NE(header.find(line), std::string::npos) << line << " in\n" << header;
    expect_orientation(read_volume(path), *oriented_volume().orientation());
}

TEST(MetaImageOrientation, WrongCountIsAnError) {
    ScratchDir dir;
    std::string path = dir.file("bad.mha");
    write_file(path,
               "NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\n"
               "TransformMatrix = 1 0 0 0 1 0\nElementDataFile = LOCAL\n" +
                   int16_voxels());
    try {
        read_volume(path);
        FAIL() << "read a 6-value TransformMatrix";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("TransformMatrix: has 6 values"),
                  std::string::npos)
            << e.what();
    }
}

// --- NIfTI ----------------------------------------------------------------------

// Writes 4 x 3 x 2 int16 voxels (i - 7) with the NIfTI library; `set` sets the
// transforms of its image.
template <typename F>
void write_with_library(const std::string& path, F&& set) {
    const std::int64_t dims[8] = {3, 4, 3, 2, 1, 1, 1, 1};
    nifti_image* image = nifti_make_new_nim(dims, DT_INT16, 1);
    ASSERT_NE(image, nullptr);
    for (int i = 0; i < 24; ++i)
        static_cast<std::int16_t*>(image->data)[i] = std::int16_t(i - 7);
    image->dx = image->pixdim[1] = 0.5;
    image->dy = image->pixdim[2] = 0.75;
    image->dz = image->pixdim[3] = 2.0;
    image->xyz_units = NIFTI_UNITS_MM;
    image->nifti_type = NIFTI_FTYPE_NIFTI1_1;
    image->qform_code = image->sform_code = 0;
    set(*image);
    ASSERT_EQ(nifti_set_filenames(image, path.c_str(), 0, 1), 0);
    nifti_image_write(image);
    nifti_image_free(image);
}

TEST(NiftiOrientation, SformComesFirstAndIsConvertedToLps) {
    ScratchDir dir;
    std::string path = dir.file("sform.nii");
    write_with_library(path, [](nifti_image& image) {
        image.sform_code = NIFTI_XFORM_SCANNER_ANAT;
        // RAS: i towards anterior, j towards the right, k superior.
        const double m[3][4] = {{0, -0.75, 0, 10.5}, {0.5, 0, 0, -20.25}, {0, 0, 2, 30}};
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) image.sto_xyz.m[r][c] = m[r][c];
        // A qform that disagrees, which the sform overrides.
        image.qform_code = NIFTI_XFORM_SCANNER_ANAT;
        image.quatern_b = image.quatern_c = image.quatern_d = 0;
        image.qfac = 1;
    });
    Volume v = read_volume(path);
    expect_orientation(v, *oriented_volume().orientation());
    EXPECT_EQ(anatomical_code(v.orientation()->axes), "ALS");
}

TEST(NiftiOrientation, QformWhenThereIsNoSform) {
    ScratchDir dir;
    std::string path = dir.file("qform.nii");
    write_with_library(path, [](nifti_image& image) {
        image.qform_code = NIFTI_XFORM_ALIGNED_ANAT;
        // 180 degrees about z (b = c = 0, d = 1), and qfac -1 flips k.
        image.quatern_b = image.quatern_c = 0;
        image.quatern_d = 1;
        image.qoffset_x = 10, image.qoffset_y = 20, image.qoffset_z = 30;
        image.qfac = -1;
    });
    Orientation expected;
    // RAS (-1, 0, 0), (0, -1, 0), (0, 0, -1), in LPS:
    expected.axes = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}};
    expected.origin = {-10, -20, 30};
    Volume v = read_volume(path);
    expect_orientation(v, expected);
    EXPECT_EQ(anatomical_code(v.orientation()->axes), "LPI");
}

TEST(NiftiOrientation, NoneWithoutCodes) {
    ScratchDir dir;
    std::string path = dir.file("analyze.nii");
    write_with_library(path, [](nifti_image&) {});
    EXPECT_FALSE(read_volume(path).orientation());
}

struct NiftiImageFree {
    void operator()(nifti_image* image) const { nifti_image_free(image); }
};

// What the NIfTI library reads from a file that volvis wrote.
void expect_library_reads(const std::string& path, const Volume& v, int datatype) {
    std::unique_ptr<nifti_image, NiftiImageFree> image(nifti_image_read(path.c_str(), 1));
    ASSERT_TRUE(image) << path;
    EXPECT_EQ(image->nifti_type, NIFTI_FTYPE_NIFTI1_1);
    EXPECT_EQ(image->datatype, datatype);
    EXPECT_EQ(image->nx, v.dims().x);
    EXPECT_EQ(image->ny, v.dims().y);
    EXPECT_EQ(image->nz, v.dims().z);
    EXPECT_FLOAT_EQ(float(image->dx), v.spacing().x);
    EXPECT_FLOAT_EQ(float(image->dy), v.spacing().y);
    EXPECT_FLOAT_EQ(float(image->dz), v.spacing().z);
    EXPECT_EQ(image->scl_slope, 1.0);
    EXPECT_EQ(image->xyz_units, NIFTI_UNITS_MM);
    ASSERT_EQ(std::size_t(image->nvox * image->nbyper), v.byte_size());
    EXPECT_EQ(std::memcmp(image->data, v.bytes().data(), v.byte_size()), 0);
    ASSERT_TRUE(v.orientation());
    EXPECT_EQ(image->sform_code, NIFTI_XFORM_SCANNER_ANAT);
    EXPECT_EQ(image->qform_code, NIFTI_XFORM_SCANNER_ANAT);
    const Orientation& o = *v.orientation();
    for (int r = 0; r < 3; ++r) {
        double sign = r < 2 ? -1.0 : 1.0;  // RAS from LPS
        for (int c = 0; c < 3; ++c) {
            double expected = sign * o.axes[std::size_t(c)][r] * v.spacing()[c];
            EXPECT_NEAR(image->sto_xyz.m[r][c], expected, 1e-6) << r << c;
            EXPECT_NEAR(image->qto_xyz.m[r][c], expected, 1e-5) << r << c;
        }
        EXPECT_NEAR(image->sto_xyz.m[r][3], sign * o.origin[r], 1e-5);
        EXPECT_NEAR(image->qto_xyz.m[r][3], sign * o.origin[r], 1e-5);
    }
}

TEST(NiftiWriter, TheLibraryReadsVoxelsTypesAndTransforms) {
    ScratchDir dir;
    struct Case {
        VoxelType type;
        int datatype;
    };
    for (Case c :
         {Case{VoxelType::UInt8, DT_UINT8}, Case{VoxelType::UInt16, DT_UINT16},
          Case{VoxelType::Int16, DT_INT16}, Case{VoxelType::Float32, DT_FLOAT32}}) {
        Volume v({5, 4, 3}, c.type, {0.5f, 0.75f, 2.f});
        for (int z = 0; z < 3; ++z)
            for (int y = 0; y < 4; ++y)
                for (int x = 0; x < 5; ++x) {
                    std::size_t i = v.index(x, y, z);
                    visit_voxel_type(c.type, [&](auto t) {
                        v.data<decltype(t)>()[i] = decltype(t)(i * 3 + 1);
                    });
                }
        v.update_range();
        v.set_orientation(oriented_volume().orientation());
        for (const char* name : {"out.nii", "out.nii.gz"}) {
            SCOPED_TRACE(std::string(to_string(c.type)) + " " + name);
            write_volume(v, dir.file(name));
            expect_library_reads(dir.file(name), v, c.datatype);
            Volume back = read_volume(dir.file(name));
            expect_same_voxels(back, v);
            EXPECT_EQ(back.spacing(), v.spacing());
            expect_orientation(back, *v.orientation());
        }
    }
}

TEST(NiftiWriter, AnObliqueOrientationSurvivesToFloatPrecision) {
    ScratchDir dir;
    Volume v = oriented_volume();
    Orientation o;
    const double a = 0.4;
    o.axes = {
        {{std::cos(a), std::sin(a), 0}, {-std::sin(a), std::cos(a), 0}, {0, 0, -1}}};
    o.origin = {-90.25, 100.5, -60.125};  // exact in float, as NIfTI-1 stores it
    v.set_orientation(o);
    write_volume(v, dir.file("oblique.nii"));
    expect_orientation(read_volume(dir.file("oblique.nii")), o, 1e-6);
}

TEST(NiftiWriter, WithoutOrientationTheCodesAreZero) {
    ScratchDir dir;
    Volume v({4, 3, 2}, VoxelType::UInt8, {1.5f, 1.f, 1.f});
    write_volume(v, dir.file("plain.nii"));
    std::unique_ptr<nifti_image, NiftiImageFree> image(
        nifti_image_read(dir.file("plain.nii").c_str(), 0));
    ASSERT_TRUE(image);
    EXPECT_EQ(image->sform_code, 0);
    EXPECT_EQ(image->qform_code, 0);
    EXPECT_FLOAT_EQ(float(image->dx), 1.5f);
    EXPECT_FALSE(read_volume(dir.file("plain.nii")).orientation());
}

TEST(NiftiWriter, RefusesAnalyzePairs) {
    ScratchDir dir;
    try {
        write_volume(oriented_volume(), dir.file("pair.hdr"));
        FAIL() << "wrote a .hdr";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("one .nii or .nii.gz file"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir.file("pair.hdr")));
}

// --- DICOM and OME-Zarr ---------------------------------------------------------

TEST(DicomOrientation, FromTheFirstSliceAlongTheNormal) {
    ScratchDir dir;
    testing::dicom::write_series(dir, {});  // GDCM: coronal slices at y = 10, 12.5, ...
    Volume v = read_volume(dir.path().string());
    Orientation expected;
    expected.axes = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}};
    // The first slice's Image Position (Patient) as pydicom reads it: GDCM writes a 2-D
    // image's origin with its two components, so z is 0, not the 30 the support asks for.
    expected.origin = {-20, 10, 0};
    expect_orientation(v, expected);
    EXPECT_EQ(anatomical_code(v.orientation()->axes), "LIP");
}

nlohmann::json transformations(const std::string& store, int level) {
    std::ifstream in(store + "/.zattrs");
    return nlohmann::json::parse(
        in)["multiscales"][0]["datasets"][level]["coordinateTransformations"];
}

TEST(OmeZarrOrientation, AnAxisAlignedOriginIsATranslation) {
    ScratchDir dir;
    Volume v({70, 4, 3}, VoxelType::UInt8, {0.5f, 1.f, 2.f});  // two levels
    Orientation o;
    o.origin = {-10, 20, 30};
    v.set_orientation(o);
    EXPECT_TRUE(keeps_orientation(v, dir.file("a.ome.zarr")));
    write_volume(v, dir.file("a.ome.zarr"));
    nlohmann::json level0 = transformations(dir.file("a.ome.zarr"), 0);
    ASSERT_EQ(level0.size(), 2u);
    EXPECT_EQ(level0[1]["type"], "translation");
    EXPECT_EQ(level0[1]["translation"], nlohmann::json({30.0, 20.0, -10.0}));
    // Level 1's first voxel is the mean of level 0's first two along each axis.
    nlohmann::json level1 = transformations(dir.file("a.ome.zarr"), 1);
    EXPECT_EQ(level1[1]["translation"], nlohmann::json({31.0, 20.5, -9.75}));
    // Read back, each level lies where the translation puts it, in a frame without
    // patient axes (OME-NGFF has none).
    Volume read = read_volume(dir.file("a.ome.zarr"));
    ASSERT_TRUE(read.orientation());
    EXPECT_EQ(read.orientation()->origin, o.origin);
    EXPECT_EQ(read.orientation()->axes, o.axes);
    EXPECT_FALSE(read.orientation()->patient);
    Volume coarse = read_volume(dir.file("a.ome.zarr") + "/1");
    ASSERT_TRUE(coarse.orientation());
    EXPECT_EQ(coarse.orientation()->origin, (Vec3d{-9.75, 20.5, 31.0}));

    v.set_orientation(oriented_volume().orientation());  // rotated: not expressible
    EXPECT_FALSE(keeps_orientation(v, dir.file("b.ome.zarr")));
    write_volume(v, dir.file("b.ome.zarr"));
    EXPECT_EQ(transformations(dir.file("b.ome.zarr"), 0).size(), 1u);
}

TEST(KeepsOrientation, ByFormat) {
    Volume v = oriented_volume();
    EXPECT_TRUE(keeps_orientation(v, "a.nrrd"));
    EXPECT_TRUE(keeps_orientation(v, "a.mha"));
    EXPECT_TRUE(keeps_orientation(v, "a.nii.gz"));
    EXPECT_FALSE(keeps_orientation(v, "a.fld"));
    EXPECT_FALSE(keeps_orientation(v, "a.raw"));
    v.set_orientation(std::nullopt);
    EXPECT_TRUE(keeps_orientation(v, "a.fld"));  // nothing to lose
}

}  // namespace
}  // namespace volvis::io
