// The shared real volumes load with the dimensions, types and value ranges their README
// states, through the readers of the classic formats.
#include <gtest/gtest.h>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"
#include "volvis/io/volume_io.h"

namespace volvis::io {
namespace {

using testing::dataset_path;
using testing::ScratchDir;

ReadOptions cthead_layout() {
    RawLayout raw;
    raw.dims = {256, 256, 0};
    raw.type = VoxelType::Int16;
    raw.byte_order = ByteOrder::Big;
    raw.spacing = {1.f, 1.f, 2.f};  // the voxel aspect of the Stanford archive
    ReadOptions options;
    options.raw = raw;
    options.slice_stack = true;
    return options;
}

void expect_volume(const Volume& v, Vec3i dims, VoxelType type, float lo, float hi) {
    EXPECT_EQ(v.dims(), dims);
    EXPECT_EQ(v.type(), type);
    EXPECT_EQ(v.range().min, lo);
    EXPECT_EQ(v.range().max, hi);
}

TEST(Datasets, CtHeadSliceStack) {
    VOLVIS_REQUIRE_DATASETS();
    Volume v = read_volume(dataset_path("CThead/CThead.1"), cthead_layout());
    expect_volume(v, {256, 256, 113}, VoxelType::Int16, 0.f, 3272.f);
    EXPECT_EQ(v.spacing(), Vec3f(1.f, 1.f, 2.f));
}

TEST(Datasets, WalnutVoreenHeader) {
    VOLVIS_REQUIRE_DATASETS();
    Volume v = read_volume(dataset_path("voreen/walnut.dat"));
    expect_volume(v, {128, 96, 114}, VoxelType::UInt16, 0.f, 22526.f);
    EXPECT_EQ(v.spacing(), Vec3f(1.f, 1.f, 1.f));
}

TEST(Datasets, NucleonVoreenHeader) {
    VOLVIS_REQUIRE_DATASETS();
    Volume v = read_volume(dataset_path("voreen/nucleon.dat"));
    expect_volume(v, {41, 41, 41}, VoxelType::UInt8, 0.f, 249.f);
}

TEST(Datasets, NucleonAsRaw) {
    VOLVIS_REQUIRE_DATASETS();
    ReadOptions options;
    options.raw =
        RawLayout{{41, 41, 41}, VoxelType::UInt8, ByteOrder::Little, 0, {1, 1, 1}};
    Volume raw = read_volume(dataset_path("voreen/nucleon.raw"), options);
    testing::classic::expect_same_voxels(raw,
                                         read_volume(dataset_path("voreen/nucleon.dat")));
}

TEST(Datasets, ChristmasTreeTuWienDat) {
    VOLVIS_REQUIRE_DATASETS();
    Volume v = read_volume(dataset_path("christmastree128x124x128.dat"));
    expect_volume(v, {128, 124, 128}, VoxelType::UInt16, 0.f, 2664.f);
}

TEST(Datasets, CtHeadThroughFldIsVoxelIdentical) {
    VOLVIS_REQUIRE_DATASETS();
    Volume head = read_volume(dataset_path("CThead"), cthead_layout());
    ScratchDir dir;
    write_volume(head, dir.file("cthead.fld"));
    Volume back = read_volume(dir.file("cthead.fld"));
    EXPECT_EQ(back.type(), VoxelType::Int16);
    testing::classic::expect_same_voxels(back, head);
}

}  // namespace
}  // namespace volvis::io
