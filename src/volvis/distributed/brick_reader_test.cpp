// Reading bricks by offsets: the raw sources of the formats that have one, and bricks
// read from them equal to the same voxels of the volume read whole.
#include "volvis/distributed/brick_reader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"
#include "volvis/distributed/part.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis::distributed {
namespace {

using testing::ScratchDir;

Volume sample_volume(VoxelType type) {
    Volume ct = make_ct_like(24);
    Volume v({23, 17, 19}, type, {1.f, 0.5f, 2.f});
    for (int z = 0; z < 19; ++z)
        for (int y = 0; y < 17; ++y)
            for (int x = 0; x < 23; ++x) {
                // The CT-like values (0 to 255), widened where the type holds more.
                const float value =
                    type == VoxelType::UInt8
                        ? ct.value(x, y, z)
                        : ct.value(x, y, z) * 40.f - 300.f * (type == VoxelType::Int16);
                visit_voxel_type(type, [&](auto t) {
                    v.data<decltype(t)>()[v.index(x, y, z)] = decltype(t)(value);
                });
            }
    v.update_range();
    return v;
}

void expect_same_voxels(const Volume& a, const Volume& b) {
    ASSERT_EQ(a.dims(), b.dims());
    ASSERT_EQ(a.type(), b.type());
    EXPECT_EQ(a.spacing(), b.spacing());
    ASSERT_EQ(a.byte_size(), b.byte_size());
    EXPECT_TRUE(std::equal(a.bytes().begin(), a.bytes().end(), b.bytes().begin()));
    EXPECT_EQ(a.range().min, b.range().min);
    EXPECT_EQ(a.range().max, b.range().max);
}

// Every brick of a few splits, with ghosts, read by offsets.
void expect_bricks_read_alike(const std::string& path,
                              const io::ReadOptions& options = {}) {
    SCOPED_TRACE(path);
    const Volume whole = io::read_volume(path, options);
    const std::optional<io::RawSource> source = io::raw_source(path, options);
    ASSERT_TRUE(source);
    EXPECT_EQ(source->layout.dims, whole.dims());
    EXPECT_EQ(source->layout.type, whole.type());
    EXPECT_EQ(source->layout.spacing, whole.spacing());
    for (int n : {1, 3, 8}) {
        KdSplit split(whole.dims(), n);
        for (int i = 0; i < n; ++i) {
            const VoxelBox box = split.with_ghosts(i, 2);
            expect_same_voxels(read_brick(*source, box, options), cut_part(whole, box));
        }
    }
}

TEST(BrickReader, ReadsBricksOfRawVoreenNrrdMetaImageAndAvsFiles) {
    ScratchDir dir;
    for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::Float32}) {
        const Volume v = sample_volume(type);
        io::write_volume(v, dir.file("v.raw"));   // v.raw and a Voreen v.dat beside it
        io::write_volume(v, dir.file("v.nrrd"));  // attached
        io::write_volume(v, dir.file("d.nhdr"));  // detached, beside d.raw
        io::write_volume(v, dir.file("v.mha"));   // data in the same file
        io::write_volume(v, dir.file("m.mhd"));   // beside m.raw
        io::write_volume(v, dir.file("v.fld"));
        for (const char* name : {"v.dat", "v.nrrd", "d.nhdr", "v.mha", "m.mhd", "v.fld"})
            expect_bricks_read_alike(dir.file(name));
        io::ReadOptions raw;
        raw.raw = io::RawLayout{v.dims(), type, io::ByteOrder::Little, 0, v.spacing()};
        expect_bricks_read_alike(dir.file("v.raw"), raw);
    }
}

TEST(BrickReader, ReadsBricksOfABigEndianSliceStackAndATuWienDat) {
    ScratchDir dir;
    const Volume v = sample_volume(VoxelType::Int16);
    for (int z = 0; z < v.dims().z; ++z) {
        std::string bytes(7, 'h');  // a header to skip
        for (int y = 0; y < v.dims().y; ++y)
            for (int x = 0; x < v.dims().x; ++x) {
                auto u = std::uint16_t(v.data<std::int16_t>()[v.index(x, y, z)]);
                bytes += char(u >> 8), bytes += char(u & 0xff);
            }
        testing::write_file(dir.file("s." + std::to_string(z + 1)), bytes);
    }
    io::ReadOptions stack;
    stack.slice_stack = true;
    stack.raw =
        io::RawLayout{{23, 17, 0}, VoxelType::Int16, io::ByteOrder::Big, 7, v.spacing()};
    expect_bricks_read_alike(dir.file("s"), stack);

    const Volume u = sample_volume(VoxelType::UInt16);
    std::string dat;
    for (int d : {23, 17, 19}) dat += char(d & 0xff), dat += char(d >> 8);
    for (std::size_t i = 0; i < u.voxel_count(); ++i) {
        std::uint16_t w = u.data<std::uint16_t>()[i];
        dat += char(w & 0xff), dat += char(w >> 8);
    }
    testing::write_file(dir.file("tree.dat"), dat);
    // The TU Wien format has no spacing.
    const Volume read = io::read_volume(dir.file("tree.dat"));
    ASSERT_EQ(read.dims(), u.dims());
    expect_bricks_read_alike(dir.file("tree.dat"));
}

TEST(BrickReader, RunsMergeWhereTheFileIsContiguous) {
    io::RawSource source{
        {"f"},
        io::RawLayout{
            {10, 8, 6}, VoxelType::UInt16, io::ByteOrder::Little, 100, {1, 1, 1}}};
    // Whole planes: one run.
    std::vector<ReadRun> runs = brick_runs(source, {{0, 0, 2}, {9, 7, 4}});
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].offset, 100u + 2u * 10 * 8 * 2);
    EXPECT_EQ(runs[0].bytes, 3u * 10 * 8 * 2);
    // Whole rows: one run per plane; part rows: one per row.
    EXPECT_EQ(brick_runs(source, {{0, 2, 1}, {9, 5, 3}}).size(), 3u);
    EXPECT_EQ(brick_runs(source, {{1, 2, 1}, {9, 5, 3}}).size(), 12u);
}

// Boxes narrower than the rows: rows near each other are read together, rows farther
// apart than a read spans one by one; either way the voxels are those of the file.
TEST(BrickReader, ReadsRowsNearAndFarApart) {
    ScratchDir dir;
    for (int width : {40, 40000}) {  // rows of 80 bytes and of 80 KB
        SCOPED_TRACE(width);
        Volume v({width, 3, 4}, VoxelType::UInt16);
        for (std::size_t i = 0; i < v.voxel_count(); ++i)
            v.data<std::uint16_t>()[i] = std::uint16_t(i * 7 % 65521);
        v.update_range();
        const std::string path = dir.file("rows" + std::to_string(width) + ".nrrd");
        io::write_volume(v, path);
        const io::RawSource source = *io::raw_source(path, {});
        for (const VoxelBox box :
             {VoxelBox{{5, 0, 0}, {9, 2, 3}}, VoxelBox{{0, 1, 1}, {width - 2, 2, 3}},
              VoxelBox{{width - 1, 0, 2}, {width - 1, 2, 3}}})
            expect_same_voxels(read_brick(source, box, {}), cut_part(v, box));
    }
}

TEST(BrickReader, RefusesVolumesThatMustBeReadWhole) {
    EXPECT_FALSE(io::raw_source("builtin:sphere", {}));
    ScratchDir dir;
    io::WriteOptions gzip;
    gzip.gzip = true;
    io::write_volume(sample_volume(VoxelType::UInt8), dir.file("g.nrrd"), gzip);
    io::write_volume(sample_volume(VoxelType::UInt8), dir.file("g.mha"), gzip);
    EXPECT_FALSE(io::raw_source(dir.file("g.nrrd"), {}));
    EXPECT_FALSE(io::raw_source(dir.file("g.mha"), {}));
    EXPECT_THROW(io::raw_source(dir.file("missing.dat"), {}), Error);
}

TEST(BrickReader, NamesATruncatedFile) {
    ScratchDir dir;
    const Volume v = sample_volume(VoxelType::UInt8);
    io::write_volume(v, dir.file("v.raw"));
    const io::RawSource source = *io::raw_source(dir.file("v.dat"), {});
    std::filesystem::resize_file(dir.file("v.raw"), 1000);
    try {
        read_brick(source, {{0, 0, 10}, {22, 16, 18}}, {});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("v.raw: truncated"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace volvis::distributed
