#include "volvis/io/hdf5.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "reader_test_support.h"
#include "test_support.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {
namespace {

using testing::problem_of;
using testing::ScratchDir;

template <typename T>
hid_t native_type() {
    if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
    if constexpr (std::is_same_v<T, std::int16_t>) return H5T_NATIVE_INT16;
    if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
    if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
    return H5T_NATIVE_DOUBLE;
}

// Writes `values` as the dataset `name` (groups made on the way) of shape `shape`, C
// order, stored as `file_type`, through the HDF5 library; chunked and deflated when
// `chunk` is given.
template <typename T>
void write_dataset(const std::string& path, const std::string& name,
                   const std::vector<hsize_t>& shape, const std::vector<T>& values,
                   hid_t file_type, const std::vector<hsize_t>& chunk = {}) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the first H5Fopen fails
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0) file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    hid_t space = H5Screate_simple(int(shape.size()), shape.data(), nullptr);
    hid_t links = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(links, 1);
    hid_t create = H5Pcreate(H5P_DATASET_CREATE);
    if (!chunk.empty()) {
        H5Pset_chunk(create, int(chunk.size()), chunk.data());
        H5Pset_deflate(create, 6);
    }
    hid_t dataset =
        H5Dcreate2(file, name.c_str(), file_type, space, links, create, H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    ASSERT_GE(
        H5Dwrite(dataset, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
        0);
    H5Dclose(dataset);
    H5Pclose(create);
    H5Pclose(links);
    H5Sclose(space);
    H5Fclose(file);
}

// Value x + 10 y + 100 z - 50 at each voxel of a 4x3x2 volume.
template <typename T>
std::vector<T> pattern() {
    std::vector<T> values;
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) values.push_back(T(x + 10 * y + 100 * z - 50));
    return values;
}

void expect_pattern(const Volume& v) {
    ASSERT_EQ(v.dims(), (Vec3i{4, 3, 2}));
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x)
                EXPECT_EQ(v.value(x, y, z), float(x + 10 * y + 100 * z - 50));
}

TEST(Hdf5, ReadsANamedDatasetOfAnyRealType) {
    ScratchDir dir;
    std::string path = dir.file("cells.h5");
    write_dataset(path, "/a/int16", {2, 3, 4}, pattern<std::int16_t>(), H5T_STD_I16BE);
    write_dataset(path, "/a/int32", {2, 3, 4}, pattern<std::int32_t>(), H5T_NATIVE_INT32,
                  {1, 2, 3});
    write_dataset(path, "/a/double", {1, 2, 3, 4}, pattern<double>(), H5T_NATIVE_DOUBLE);
    EXPECT_TRUE(is_hdf5_dataset_path(path + ":/a/int16"));
    EXPECT_FALSE(is_hdf5_dataset_path(path));
    for (auto [name, type] : {std::pair{"/a/int16", VoxelType::Int16},
                              std::pair{"/a/int32", VoxelType::Float32},
                              std::pair{"/a/double", VoxelType::Float32}}) {
        SCOPED_TRACE(name);
        FileList files;
        Volume v = read_volume(path + ":" + name, {}, &files);
        EXPECT_EQ(files, FileList{path});
        EXPECT_EQ(v.type(), type);
        expect_pattern(v);
        EXPECT_EQ(v.range().min, -50.f);
        EXPECT_EQ(v.range().max, 73.f);
    }
}

TEST(Hdf5, AFileOfOneDatasetOpensItAndOneOfSeveralNamesThem) {
    ScratchDir dir;
    std::string one = dir.file("one.h5"), two = dir.file("two.h5");
    write_dataset(one, "/deep/in/here", {2, 3, 4}, pattern<float>(), H5T_NATIVE_FLOAT);
    expect_pattern(read_volume(one));
    write_dataset(two, "/x", {2, 3, 4}, pattern<float>(), H5T_NATIVE_FLOAT);
    write_dataset(two, "/y", {2, 3, 4}, pattern<float>(), H5T_NATIVE_FLOAT);
    EXPECT_EQ(problem_of(two), "holds 2 datasets ('/x', '/y'); name one as FILE:/PATH");
}

TEST(Hdf5, BadInputsAreRefused) {
    ScratchDir dir;
    std::string path = dir.file("cells.h5");
    write_dataset(path, "/flat", {3, 4}, std::vector<float>(12), H5T_NATIVE_FLOAT);
    write_dataset(path, "/wide", {2, 2, 3, 4}, std::vector<float>(48), H5T_NATIVE_FLOAT);
    EXPECT_EQ(problem_of(path + ":/flat"),
              "dataset '/flat' has 2 dimensions; 3 are read (or more of size 1)");
    EXPECT_EQ(problem_of(path + ":/wide"),
              "dataset '/wide' has 4 dimensions; 3 are read (or more of size 1)");
    EXPECT_EQ(problem_of(path + ":/missing/data"), "no dataset '/missing/data'");
    std::string text = dir.file("text.h5");
    testing::write_file(text, "not HDF5 at all");
    EXPECT_EQ(problem_of(text), "not an HDF5 file, or a damaged one");
    // Half a file: the superblock promises more than there is.
    std::string whole = testing::read_file(path);
    std::string half = dir.file("half.h5");
    testing::write_file(half, whole.substr(0, whole.size() / 2));
    EXPECT_NE(problem_of(half + ":/wide"), "(read without an error)");
}

TEST(Hdf5, ADatasetOverTheMemoryBudgetIsRefused) {
    ScratchDir dir;
    std::string path = dir.file("big.h5");
    write_dataset(path, "/v", {16, 16, 16}, std::vector<std::uint8_t>(4096, 7),
                  H5T_NATIVE_UINT8, {8, 8, 8});
    testing::expect_budget_honoured(path, 4096);
}

// BigDataViewer's XML as its writers lay it out (bdv_xml.h), for setup `setup` of the
// HDF5 file `h5_name`, voxel size `size` ("x y z").
std::string bdv_xml(const std::string& h5_name, const std::string& size, int setup = 0) {
    return R"(<?xml version="1.0" encoding="UTF-8"?>
<SpimData version="0.2">
  <BasePath type="relative">.</BasePath>
  <SequenceDescription>
    <ImageLoader format="bdv.hdf5">
      <hdf5 type="relative">)" +
           h5_name + R"(</hdf5>
    </ImageLoader>
    <ViewSetups>
      <ViewSetup>
        <id>)" +
           std::to_string(setup) +
           R"(</id>
        <size>4 3 2</size>
        <voxelSize>
          <unit>micrometer</unit>
          <size>)" +
           size + R"(</size>
        </voxelSize>
      </ViewSetup>
    </ViewSetups>
  </SequenceDescription>
</SpimData>
)";
}

TEST(BigDataViewer, TheVoxelSizeComesFromTheXmlBesideTheFile) {
    ScratchDir dir;
    std::string path = dir.file("cells.h5");
    // z y x = 2 x 3 x 4, so that x, y and z differ in size and spacing.
    write_dataset(path, "/t00000/s00/0/cells", {2, 3, 4}, pattern<std::int16_t>(),
                  H5T_NATIVE_INT16);
    write_dataset(path, "/t00000/s00/1/cells", {1, 2, 2}, std::vector<std::int16_t>(4),
                  H5T_NATIVE_INT16);
    EXPECT_EQ(read_volume(path).spacing(), (Vec3f{1.f, 1.f, 1.f}));
    testing::write_file(dir.file("cells.xml"), bdv_xml("cells.h5", "0.5 0.25 2"));
    FileList files;
    Volume v = read_volume(path, {}, &files);
    expect_pattern(v);
    EXPECT_EQ(v.spacing(), (Vec3f{0.5f, 0.25f, 2.f}));
    EXPECT_EQ(files, (FileList{path, dir.file("cells.xml")}));
    // The coarser level is no setup's full resolution: its spacing is not the XML's.
    EXPECT_EQ(read_volume(path + ":/t00000/s00/1/cells").spacing(),
              (Vec3f{1.f, 1.f, 1.f}));
    // An XML of the same stem that names another file is not this file's.
    testing::write_file(dir.file("cells.xml"), bdv_xml("other.h5", "0.5 0.25 2"));
    EXPECT_EQ(read_volume(path).spacing(), (Vec3f{1.f, 1.f, 1.f}));
}

TEST(BigDataViewer, TheXmlOpensTheFileItNames) {
    ScratchDir dir;
    std::filesystem::create_directories(dir.path() / "data");
    write_dataset(dir.file("data/cells.h5"), "/t00000/s03/0/cells", {2, 3, 4},
                  pattern<float>(), H5T_NATIVE_FLOAT);
    std::string xml = dir.file("project.xml");
    testing::write_file(xml, bdv_xml("data/cells.h5", "1.5 1 0.75", 3));
    FileList files;
    Volume v = read_volume(xml, {}, &files);
    expect_pattern(v);
    EXPECT_EQ(v.spacing(), (Vec3f{1.5f, 1.f, 0.75f}));
    EXPECT_EQ(files, (FileList{xml, dir.file("data/cells.h5")}));
    testing::write_file(xml, bdv_xml("missing.h5", "1 1 1"));
    EXPECT_EQ(problem_of(xml),
              "the HDF5 file it names, '" + dir.file("missing.h5") + "', does not exist");
}

TEST(BigDataViewer, AMalformedCompanionIsAnErrorNamingIt) {
    ScratchDir dir;
    std::string path = dir.file("cells.h5");
    write_dataset(path, "/t00000/s00/0/cells", {2, 3, 4}, pattern<std::int16_t>(),
                  H5T_NATIVE_INT16);
    std::string xml = bdv_xml("cells.h5", "0.5 0.25 2");
    testing::write_file(dir.file("cells.xml"), xml.substr(0, xml.size() / 2));
    try {
        read_volume(path);
        FAIL() << "read a volume beside a truncated XML";
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_EQ(message.rfind(dir.file("cells.xml") + ": malformed XML at line ", 0),
                  0u)
            << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace volvis::io
