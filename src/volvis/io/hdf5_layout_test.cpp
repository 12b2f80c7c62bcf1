#include "volvis/io/hdf5_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "volvis/util/error.h"

namespace volvis::io {
namespace {

const std::string kPath = "cells.h5";

template <typename F>
std::string problem_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return std::string(e.what()).substr(kPath.size() + 2);
    }
    return "(no error)";
}

TEST(Hdf5Layout, APathSplitsAtTheFirstFileItNames) {
    const std::vector<std::string> files = {"a.h5", "b:/c.h5", "d.h5:/x"};
    auto is_file = [&](const std::string& name) {
        return std::find(files.begin(), files.end(), name) != files.end();
    };
    auto split = [&](const std::string& path) {
        Hdf5Path p = split_hdf5_path(path, is_file);
        return p.file + "|" + p.dataset;
    };
    EXPECT_EQ(split("a.h5"), "a.h5|");
    EXPECT_EQ(split("a.h5:/v/w"), "a.h5|/v/w");
    EXPECT_EQ(split("b:/c.h5:/v"), "b:/c.h5|/v");
    EXPECT_EQ(split("d.h5:/x"), "d.h5:/x|");  // a file of that whole name
    EXPECT_EQ(split("e.h5:/v"), "e.h5:/v|");  // no file: the reader says so
    EXPECT_EQ(split("a.h5:v"), "a.h5:v|");
}

TEST(Hdf5Layout, AFileWithoutADatasetOpensItsFullResolutionOrItsOnlyDataset) {
    const std::string bdv = "/t00000/s00/0/cells",
                      imaris = std::string(kImarisChannel) + "/Data";
    EXPECT_EQ(default_hdf5_dataset(kPath, {"/s00/resolutions", "/s00/subdivisions", bdv,
                                           "/t00000/s00/1/cells"}),
              bdv);
    EXPECT_EQ(
        default_hdf5_dataset(
            kPath, {"/DataSet/ResolutionLevel 1/TimePoint 0/Channel 0/Data", imaris}),
        imaris);
    EXPECT_EQ(default_hdf5_dataset(kPath, {"/deep/in/here"}), "/deep/in/here");
    EXPECT_EQ(problem_of([] { default_hdf5_dataset(kPath, {}); }), "holds no dataset");
    EXPECT_EQ(problem_of([] {
                  default_hdf5_dataset(kPath, {"/a", "/b"});
              }),
              "holds 2 datasets ('/a', '/b'); name one as FILE:/PATH");
    EXPECT_EQ(problem_of([] {
                  default_hdf5_dataset(kPath, {"/a", "/b", "/c", "/d", "/e\n"});
              }),
              "holds 5 datasets ('/a', '/b', '/c', '/d', ...); name one as FILE:/PATH");
}

TEST(Hdf5Layout, AVolumeIsTheLastThreeDimensionsReversed) {
    const std::vector<hsize_t> shape = {1, 1, 2, 3, 4};
    check_hdf5_shape(kPath, "/v", shape);
    Hdf5Dataset dataset = hdf5_dataset("/v", shape, StoredType::UInt16);
    EXPECT_EQ(dataset.name, "/v");
    EXPECT_EQ(dataset.stored, StoredType::UInt16);
    EXPECT_EQ(std::vector<std::int64_t>(dataset.dims, dataset.dims + 3),
              (std::vector<std::int64_t>{4, 3, 2}));
    EXPECT_EQ(std::vector<float>(dataset.spacing, dataset.spacing + 3),
              (std::vector<float>{1, 1, 1}));
    EXPECT_EQ(problem_of([] {
                  check_hdf5_shape(kPath, "/flat", std::vector<hsize_t>{3, 4});
              }),
              "dataset '/flat' has 2 dimensions; 3 are read (or more of size 1)");
    EXPECT_EQ(problem_of([] {
                  check_hdf5_shape(kPath, "/wide", std::vector<hsize_t>{2, 2, 3, 4});
              }),
              "dataset '/wide' has 4 dimensions; 3 are read (or more of size 1)");
    // Beyond int64: the reply's check refuses it as too large.
    EXPECT_EQ(
        hdf5_dataset("/v", std::vector<hsize_t>{1, 1, ~hsize_t(0)}, StoredType::UInt8)
            .dims[0],
        INT64_MAX);
}

TEST(Hdf5Layout, IntegersAndFloatsOfOneToEightBytesAreRead) {
    EXPECT_EQ(hdf5_stored_type(kPath, H5T_INTEGER, 1, H5T_SGN_2), StoredType::Int8);
    EXPECT_EQ(hdf5_stored_type(kPath, H5T_INTEGER, 2, H5T_SGN_NONE), StoredType::UInt16);
    EXPECT_EQ(hdf5_stored_type(kPath, H5T_INTEGER, 4, H5T_SGN_2), StoredType::Int32);
    EXPECT_EQ(hdf5_stored_type(kPath, H5T_INTEGER, 8, H5T_SGN_NONE), StoredType::UInt64);
    EXPECT_EQ(hdf5_stored_type(kPath, H5T_FLOAT, 4, H5T_SGN_ERROR), StoredType::Float32);
    EXPECT_EQ(hdf5_stored_type(kPath, H5T_FLOAT, 8, H5T_SGN_ERROR), StoredType::Float64);
    EXPECT_EQ(problem_of([] { hdf5_stored_type(kPath, H5T_FLOAT, 2, H5T_SGN_ERROR); }),
              "element type of 2 bytes is not read (integers and floats only)");
    EXPECT_EQ(problem_of([] { hdf5_stored_type(kPath, H5T_STRING, 1, H5T_SGN_NONE); }),
              "element type of 1 bytes is not read (integers and floats only)");
}

TEST(Hdf5Layout, AnImarisImageCutsTheDatasetAndGivesItsSpacing) {
    EXPECT_EQ(parse_imaris_number(std::string("7\0\0", 3)), 7.0);
    EXPECT_EQ(parse_imaris_number(" -1.25 "), -1.25);
    EXPECT_EQ(parse_imaris_number(std::string("1\0"
                                              "2",
                                              3)),
              1.0);
    EXPECT_EQ(parse_imaris_number("seven"), std::nullopt);
    EXPECT_EQ(parse_imaris_number(""), std::nullopt);

    // Imaris pads 7x6x5 to chunks of 8; the extent spans 7, 6 and 5 voxels.
    Hdf5Dataset dataset =
        hdf5_dataset("/v", std::vector<hsize_t>{8, 8, 8}, StoredType::UInt8);
    ImarisImage image;
    image.size[0] = 7, image.size[1] = 6, image.size[2] = 5;
    image.extent_min[0] = -1, image.extent_min[1] = -1, image.extent_min[2] = -1;
    image.extent_max[0] = -1 + 7 * 0.5, image.extent_max[1] = -1 - 6 * 2.0;
    image.extent_max[2] = -1 + 5 * 0.25;
    apply_imaris_image(image, dataset);
    EXPECT_EQ(std::vector<std::int64_t>(dataset.dims, dataset.dims + 3),
              (std::vector<std::int64_t>{7, 6, 5}));
    EXPECT_EQ(std::vector<float>(dataset.spacing, dataset.spacing + 3),
              (std::vector<float>{0.5f, 2.f, 0.25f}));

    // Sizes beyond the dataset, or below 1, and extents that give no float step are
    // left out.
    dataset = hdf5_dataset("/v", std::vector<hsize_t>{8, 8, 8}, StoredType::UInt8);
    image = ImarisImage{};
    image.size[0] = 9, image.size[1] = 0.5;
    image.extent_min[0] = 0, image.extent_max[0] = 1e300;  // a step beyond a float
    image.extent_min[1] = 0, image.extent_max[1] = 1e-300;
    image.extent_min[2] = 2;  // no ExtMax2
    apply_imaris_image(image, dataset);
    EXPECT_EQ(std::vector<std::int64_t>(dataset.dims, dataset.dims + 3),
              (std::vector<std::int64_t>{8, 8, 8}));
    EXPECT_EQ(std::vector<float>(dataset.spacing, dataset.spacing + 3),
              (std::vector<float>{1, 1, 1}));
}

}  // namespace
}  // namespace volvis::io
