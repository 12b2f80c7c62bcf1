#include "volvis/io/slice_stack.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.h"
#include "volvis/io/classic_io_test_support.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;
using testing::write_file;
using testing::classic::be16;
using testing::classic::error_of;
using testing::classic::names_file_and_problem;

ReadOptions slices(Vec3i dims, VoxelType type = VoxelType::Int16,
                   ByteOrder order = ByteOrder::Big) {
    RawLayout raw;
    raw.dims = dims;
    raw.type = type;
    raw.byte_order = order;
    raw.spacing = {1.f, 1.f, 2.f};
    ReadOptions options;
    options.raw = raw;
    options.slice_stack = true;
    return options;
}

// Twelve 2x1 big-endian int16 slices head.1 ... head.12, slice n holding (n, -n): ordered
// by name, head.10 would come before head.2.
void write_stack(const ScratchDir& dir, int count = 12) {
    std::filesystem::create_directories(dir.path() / "head");
    for (int n = 1; n <= count; ++n)
        write_file(dir.file("head/head." + std::to_string(n)), be16({n, -n}));
}

TEST(SliceStack, OrdersSlicesByNumber) {
    ScratchDir dir;
    write_stack(dir);
    Volume v = read_volume(dir.file("head/head.1"), slices({2, 1, 0}));
    EXPECT_EQ(v.dims(), Vec3i(2, 1, 12));
    EXPECT_EQ(v.type(), VoxelType::Int16);
    EXPECT_EQ(v.spacing(), Vec3f(1.f, 1.f, 2.f));
    for (int z = 0; z < 12; ++z) {
        EXPECT_EQ(v.value(0, 0, z), float(z + 1));
        EXPECT_EQ(v.value(1, 0, z), -float(z + 1));
    }
    EXPECT_EQ(v.range().min, -12.f);
    EXPECT_EQ(v.range().max, 12.f);
}

TEST(SliceStack, IsNamedByFolderNameOrAnySlice) {
    ScratchDir dir;
    write_stack(dir);
    for (const char* name : {"head", "head/head", "head/head.7", "head/"}) {
        SCOPED_TRACE(name);
        std::vector<std::filesystem::path> files = find_slices(dir.file(name));
        ASSERT_EQ(files.size(), 12u);
        EXPECT_EQ(files[1].filename(), "head.2");
        EXPECT_EQ(files[11].filename(), "head.12");
    }
}

TEST(SliceStack, ReadsTheFirstZSlices) {
    ScratchDir dir;
    write_stack(dir);
    Volume v = read_volume(dir.file("head/head"), slices({2, 1, 3}));
    EXPECT_EQ(v.dims(), Vec3i(2, 1, 3));
    EXPECT_EQ(v.range().max, 3.f);
}

TEST(SliceStack, ReadsLittleEndianBytes) {
    ScratchDir dir;
    write_file(dir.file("s.1"), "\x01\x02");
    write_file(dir.file("s.2"), "\x03\x04");
    Volume v = read_volume(dir.file("s"),
                           slices({1, 1, 0}, VoxelType::UInt16, ByteOrder::Little));
    EXPECT_EQ(v.value(0, 0, 0), float(0x0201));
    EXPECT_EQ(v.value(0, 0, 1), float(0x0403));
}

TEST(SliceStack, AGapInTheNumbersIsAnError) {
    ScratchDir dir;
    write_stack(dir);
    std::filesystem::remove(dir.file("head/head.5"));
    std::string path = dir.file("head/head.1");
    EXPECT_TRUE(names_file_and_problem(error_of([&] {
                                           read_volume(path, slices({2, 1, 0}));
                                       }),
                                       path, "slice 5 is missing (found 4 and 6)"));
}

TEST(SliceStack, ASliceOfTheWrongSizeIsNamed) {
    ScratchDir dir;
    write_stack(dir);
    write_file(dir.file("head/head.9"), "abc");
    EXPECT_TRUE(
        names_file_and_problem(error_of([&] {
                                   read_volume(dir.file("head"), slices({2, 1, 0}));
                               }),
                               dir.file("head/head.9"), "truncated"));
}

TEST(SliceStack, MoreSlicesAskedThanFoundIsAnError) {
    ScratchDir dir;
    write_stack(dir, 3);
    std::string path = dir.file("head");
    EXPECT_TRUE(names_file_and_problem(error_of([&] {
                                           read_volume(path, slices({2, 1, 4}));
                                       }),
                                       path,
                                       "stack has 3 slices, fewer than the 4 asked for"));
}

TEST(SliceStack, NoSlicesIsAnError) {
    ScratchDir dir;
    write_file(dir.file("other.txt"), "x");
    std::string prefix = dir.file("head");
    EXPECT_TRUE(names_file_and_problem(error_of([&] {
                                           read_volume(prefix, slices({2, 1, 0}));
                                       }),
                                       prefix, "no slice files head.1 ... head.N"));
    EXPECT_TRUE(
        names_file_and_problem(error_of([&] {
                                   read_volume(dir.path().string(), slices({2, 1, 0}));
                               }),
                               dir.path().string(), "holds no numbered slice files"));
}

TEST(SliceStack, AFolderOfTwoStacksMustBeNamedMoreClosely) {
    ScratchDir dir;
    write_file(dir.file("a.1"), "xx");
    write_file(dir.file("b.1"), "xx");
    std::string path = dir.path().string();
    EXPECT_TRUE(names_file_and_problem(error_of([&] { find_slices(path); }), path,
                                       "more than one stack"));
    EXPECT_EQ(find_slices(dir.file("b")).size(), 1u);
}

TEST(SliceStack, RefusesAVolumeOverTheMemoryBudget) {
    ScratchDir dir;
    write_stack(dir);
    ReadOptions options = slices({2, 1, 0});
    options.max_memory = 47;  // twelve slices of four bytes
    std::string path = dir.file("head");
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume(path, options); }),
                                       path, "memory budget"));
}

TEST(SliceStack, NeedsALayout) {
    ReadOptions options;
    options.slice_stack = true;
    EXPECT_TRUE(names_file_and_problem(error_of([&] { read_volume("x/head", options); }),
                                       "x/head", "--raw-dims"));
}

}  // namespace
}  // namespace volvis::io
