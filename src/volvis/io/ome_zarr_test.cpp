#include "volvis/io/ome_zarr.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::ScratchDir;
using testing::write_file;

// The analytic volumes of the round trips: every voxel distinct enough that a swapped
// axis, a misplaced chunk or a byte-order slip changes it.
double analytic(VoxelType type, int x, int y, int z) {
    switch (type) {
        case VoxelType::UInt8:
            return (x + 2 * y + 3 * z) % 256;
        case VoxelType::UInt16:
            return 40000 + x + 100 * y + 7 * z;  // above 32767: unsigned
        case VoxelType::Int16:
            return -3000 + 11 * x - 5 * y + 700 * z;
        case VoxelType::Float32:
            break;
    }
    return float(std::sin(0.1 * x) * std::cos(0.2 * y) + 0.5 * z);
}

Volume analytic_volume(VoxelType type, Vec3i dims, Vec3f spacing) {
    Volume volume(dims, type, spacing);
    visit_voxel_type(type, [&](auto t) {
        using T = decltype(t);
        for (int z = 0; z < dims.z; ++z)
            for (int y = 0; y < dims.y; ++y)
                for (int x = 0; x < dims.x; ++x)
                    volume.data<T>()[volume.index(x, y, z)] = T(analytic(type, x, y, z));
    });
    volume.update_range();
    return volume;
}

// 130 x 67 x 5: three levels (65 x 34 x 3, then 33 x 17 x 2), odd sizes, edge chunks.
constexpr Vec3i kDims{130, 67, 5};
constexpr Vec3f kSpacing{0.5f, 0.75f, 2.f};

std::string write_store(const ScratchDir& dir, VoxelType type,
                        const std::string& compression = "") {
    std::string path = dir.file("v.ome.zarr");
    WriteOptions options;
    options.compression = compression;
    write_volume(analytic_volume(type, kDims, kSpacing), path, options);
    return path;
}

void expect_one_line_error(const std::function<void()>& f, const std::string& file,
                           const std::string& problem) {
    try {
        f();
        ADD_FAILURE() << "no error; expected " << problem;
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        EXPECT_NE(message.find(file), std::string::npos) << message;
        EXPECT_NE(message.find(problem), std::string::npos) << message;
    }
}

class OmeZarrRoundTrip
    : public ::testing::TestWithParam<std::tuple<VoxelType, std::string>> {};

TEST_P(OmeZarrRoundTrip, LevelZeroHoldsTheAnalyticVolume) {
    auto [type, compression] = GetParam();
    ScratchDir dir;
    std::string path = write_store(dir, type, compression);
    FileList files;
    Volume volume = read_volume(path, {}, &files);
    ASSERT_EQ(volume.dims(), kDims);
    EXPECT_EQ(volume.type(), type);
    EXPECT_EQ(volume.spacing(), kSpacing);
    for (int z = 0; z < kDims.z; ++z)
        for (int y = 0; y < kDims.y; ++y)
            for (int x = 0; x < kDims.x; ++x)
                ASSERT_EQ(volume.value(x, y, z), float(analytic(type, x, y, z)))
                    << x << "," << y << "," << z;
    // .zgroup, .zattrs, .zarray and .zattrs of each of the three levels, and the
    // 3 x 2 x 1 chunks of level 0 only.
    EXPECT_EQ(files.size(), 2u + 3u * 2u + 6u);
    EXPECT_NE(std::find(files.begin(), files.end(), path + "/0/0/1/2"), files.end());
    // Only the store is left beside it: the temporary folder became it.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()),
              1);
}

INSTANTIATE_TEST_SUITE_P(
    TypesAndCompressions, OmeZarrRoundTrip,
    ::testing::Combine(::testing::Values(VoxelType::UInt8, VoxelType::UInt16,
                                         VoxelType::Int16, VoxelType::Float32),
                       ::testing::Values("none", "zlib", "blosc")),
    [](const auto& info) {
        return std::string(to_string(std::get<0>(info.param))) + "_" +
               std::get<1>(info.param);
    });

// A level as the test computes it: values x fastest.
struct Grid {
    Vec3i dims;
    std::vector<double> values;
    double at(int x, int y, int z) const {
        return values[std::size_t(x) +
                      std::size_t(dims.x) * (y + std::size_t(dims.y) * z)];
    }
};

// The 2x2x2 mean, written out directly: the voxels of the block that exist, rounded half
// away from zero for integers.
Grid half(const Grid& in, bool integers) {
    Grid out{{(in.dims.x + 1) / 2, (in.dims.y + 1) / 2, (in.dims.z + 1) / 2}, {}};
    for (int z = 0; z < out.dims.z; ++z)
        for (int y = 0; y < out.dims.y; ++y)
            for (int x = 0; x < out.dims.x; ++x) {
                double sum = 0;
                int n = 0;
                for (int dz = 0; dz < 2; ++dz)
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx) {
                            int i = 2 * x + dx, j = 2 * y + dy, k = 2 * z + dz;
                            if (i >= in.dims.x || j >= in.dims.y || k >= in.dims.z)
                                continue;
                            sum += in.at(i, j, k);
                            ++n;
                        }
                double mean = sum / n;
                out.values.push_back(integers ? std::round(mean) : mean);
            }
    return out;
}

class OmeZarrPyramid : public ::testing::TestWithParam<VoxelType> {};

TEST_P(OmeZarrPyramid, EachLevelIsTheTwoByTwoMeanOfTheOneBefore) {
    VoxelType type = GetParam();
    ScratchDir dir;
    std::string path = write_store(dir, type);
    Grid expected{kDims, {}};
    for (int z = 0; z < kDims.z; ++z)
        for (int y = 0; y < kDims.y; ++y)
            for (int x = 0; x < kDims.x; ++x)
                expected.values.push_back(analytic(type, x, y, z));

    ZarrStore store = ZarrStore::open(path);
    ASSERT_EQ(store.levels(), 3);  // 130 > 64, 65 > 64, then 33 x 17 x 2 fits a chunk
    for (int k = 1; k < 3; ++k) {
        expected = half(expected, type != VoxelType::Float32);
        Volume level = read_volume(path + "/" + std::to_string(k));
        ASSERT_EQ(level.dims(), expected.dims);
        EXPECT_EQ(store.level(k).dims, expected.dims);
        EXPECT_EQ(level.spacing(), kSpacing * float(1 << k));
        for (int z = 0; z < expected.dims.z; ++z)
            for (int y = 0; y < expected.dims.y; ++y)
                for (int x = 0; x < expected.dims.x; ++x)
                    ASSERT_NEAR(level.value(x, y, z), expected.at(x, y, z),
                                type == VoxelType::Float32 ? 1e-6 : 0)
                        << "level " << k << " at " << x << "," << y << "," << z;
    }
}

INSTANTIATE_TEST_SUITE_P(Types, OmeZarrPyramid,
                         ::testing::Values(VoxelType::UInt8, VoxelType::UInt16,
                                           VoxelType::Int16, VoxelType::Float32),
                         [](const auto& info) {
                             return std::string(to_string(info.param));
                         });

TEST(OmeZarrDownsample, RoundsHalvesAwayFromZero) {
    Volume volume({2, 1, 1}, VoxelType::Int16);
    volume.data<std::int16_t>()[0] = -3;
    volume.data<std::int16_t>()[1] = -4;  // mean -3.5
    EXPECT_EQ(downsample_2x(volume).value(0, 0, 0), -4.f);
    volume.data<std::int16_t>()[0] = 3;
    volume.data<std::int16_t>()[1] = 4;
    EXPECT_EQ(downsample_2x(volume).value(0, 0, 0), 4.f);
}

TEST(ZarrStore, ChunksAreFullSizeAndTheirRangesAreStored) {
    ScratchDir dir;
    std::string path = write_store(dir, VoxelType::Int16);
    ZarrStore store = ZarrStore::open(path);
    const ZarrLevel& level = store.level(0);
    EXPECT_EQ(level.chunk_shape, (Vec3i{64, 64, 64}));
    EXPECT_EQ(level.chunk_counts, (Vec3i{3, 2, 1}));
    std::vector<std::byte> bytes(level.chunk_bytes());
    for (int cy = 0; cy < 2; ++cy)
        for (int cx = 0; cx < 3; ++cx) {
            store.read_chunk(0, {cx, cy, 0}, bytes);
            const auto* chunk = reinterpret_cast<const std::int16_t*>(bytes.data());
            double lo = std::numeric_limits<double>::max(), hi = -lo;
            for (int z = 0; z < 64; ++z)
                for (int y = 0; y < 64; ++y)
                    for (int x = 0; x < 64; ++x) {
                        int vx = 64 * cx + x, vy = 64 * cy + y;
                        bool inside = vx < kDims.x && vy < kDims.y && z < kDims.z;
                        double want = inside ? analytic(VoxelType::Int16, vx, vy, z) : 0;
                        ASSERT_EQ(chunk[(z * 64 + y) * 64 + x], want);
                        if (inside) lo = std::min(lo, want), hi = std::max(hi, want);
                    }
            std::optional<ValueRange> range = store.chunk_range(0, {cx, cy, 0});
            ASSERT_TRUE(range);
            EXPECT_EQ(range->min, lo);
            EXPECT_EQ(range->max, hi);
        }
    EXPECT_THROW(store.read_chunk(0, {3, 0, 0}, bytes), Error);
}

TEST(ZarrStore, FloatChunkWithoutFiniteVoxelsHasNoRange) {
    ScratchDir dir;
    Volume volume({70, 2, 2}, VoxelType::Float32);
    for (int i = 0; i < 4; ++i)
        volume.data<float>()[volume.index(65 + i % 2, i / 2, 0)] = NAN;
    volume.update_range();
    std::string path = dir.file("nan.ome.zarr");
    write_volume(volume, path);
    ZarrStore store = ZarrStore::open(path);
    ASSERT_TRUE(store.chunk_range(0, {0, 0, 0}));
    EXPECT_EQ(store.chunk_range(0, {0, 0, 0})->max, 0.f);
    // The second chunk holds x = 64..69: 64 and 67..69 are 0, so it has a range.
    ASSERT_TRUE(store.chunk_range(0, {1, 0, 0}));
    Volume all_nan({3, 3, 3}, VoxelType::Float32);
    std::fill_n(all_nan.data<float>(), 27, NAN);
    write_volume(all_nan, dir.file("all-nan.ome.zarr"));
    EXPECT_FALSE(ZarrStore::open(dir.file("all-nan.ome.zarr")).chunk_range(0, {0, 0, 0}));
}

// A Zarr v2 array written by hand, as the spec lays it out: voxel (x, y, z) holds
// 1000 z + 10 y + x, chunks of 4 x 4 x 2 whose parts outside the 6 x 5 x 3 shape hold
// 0xBEEF (a reader must crop them), and chunk (1, 1, 1) missing (the fill value, 77).
struct HandMadeArray {
    int axes = 3;  // 2: y, x only (z = 0); 5: t, c of size 1 first
    char separator = '.';
    bool big_endian = false;
    bool zlib = false;
};

constexpr Vec3i kHandDims{6, 5, 3};

void write_hand_made(const fs::path& folder, const HandMadeArray& a) {
    fs::create_directories(folder);
    const int nz = a.axes == 2 ? 1 : kHandDims.z;
    std::string shape = a.axes == 2   ? "[5, 6]"
                        : a.axes == 3 ? "[3, 5, 6]"
                                      : "[1, 1, 3, 5, 6]";
    std::string chunks = a.axes == 2   ? "[4, 4]"
                         : a.axes == 3 ? "[2, 4, 4]"
                                       : "[1, 1, 2, 4, 4]";
    write_file((folder / ".zarray").string(),
               std::string("{\"zarr_format\": 2, \"shape\": ") + shape +
                   ", \"chunks\": " + chunks + ", \"dtype\": \"" +
                   (a.big_endian ? ">u2" : "<u2") + "\", \"compressor\": " +
                   (a.zlib ? "{\"id\": \"zlib\", \"level\": 1}" : "null") +
                   ", \"fill_value\": 77, \"order\": \"C\", \"filters\": null" +
                   (a.separator == '/' ? ", \"dimension_separator\": \"/\"" : "") + "}");
    const int cz_size = a.axes == 2 ? 1 : 2;
    for (int cz = 0; cz * cz_size < nz; ++cz)
        for (int cy = 0; cy < 2; ++cy)
            for (int cx = 0; cx < 2; ++cx) {
                if (a.axes != 2 && cx == 1 && cy == 1 && cz == 1) continue;
                std::string bytes;
                for (int z = 0; z < cz_size; ++z)
                    for (int y = 0; y < 4; ++y)
                        for (int x = 0; x < 4; ++x) {
                            int vx = 4 * cx + x, vy = 4 * cy + y, vz = cz_size * cz + z;
                            bool inside = vx < kHandDims.x && vy < kHandDims.y && vz < nz;
                            std::uint16_t v = inside ? 1000 * vz + 10 * vy + vx : 0xBEEF;
                            char hi = char(v >> 8), lo = char(v & 0xFF);
                            bytes +=
                                a.big_endian ? std::string{hi, lo} : std::string{lo, hi};
                        }
                if (a.zlib) {
                    uLongf size = compressBound(bytes.size());
                    std::string packed(size, '\0');
                    compress2(reinterpret_cast<Bytef*>(packed.data()), &size,
                              reinterpret_cast<const Bytef*>(bytes.data()), bytes.size(),
                              1);
                    bytes = packed.substr(0, size);
                }
                std::string s(1, a.separator), key;
                if (a.axes == 5) key = "0" + s + "0" + s;
                if (a.axes != 2) key += std::to_string(cz) + s;
                key += std::to_string(cy) + s + std::to_string(cx);
                fs::create_directories((folder / key).parent_path());
                write_file((folder / key).string(), bytes);
            }
}

class HandMadeZarr : public ::testing::TestWithParam<HandMadeArray> {};

TEST_P(HandMadeZarr, ReadsVoxelExactly) {
    const HandMadeArray& a = GetParam();
    ScratchDir dir;
    fs::path folder = dir.path() / "array.zarr";
    write_hand_made(folder, a);
    Volume volume = read_volume(folder.string());
    const int nz = a.axes == 2 ? 1 : kHandDims.z;
    ASSERT_EQ(volume.dims(), (Vec3i{kHandDims.x, kHandDims.y, nz}));
    EXPECT_EQ(volume.type(), VoxelType::UInt16);
    EXPECT_EQ(volume.spacing(), (Vec3f{1, 1, 1}));
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < kHandDims.y; ++y)
            for (int x = 0; x < kHandDims.x; ++x) {
                bool missing = a.axes != 2 && x >= 4 && y >= 4 && z >= 2;
                EXPECT_EQ(volume.value(x, y, z), missing ? 77.f : 1000 * z + 10 * y + x)
                    << x << "," << y << "," << z;
            }
}

INSTANTIATE_TEST_SUITE_P(Layouts, HandMadeZarr,
                         ::testing::Values(HandMadeArray{},
                                           HandMadeArray{3, '/', false, false},
                                           HandMadeArray{3, '.', true, false},
                                           HandMadeArray{3, '/', true, true},
                                           HandMadeArray{3, '.', false, true},
                                           HandMadeArray{2, '.', true, false},
                                           HandMadeArray{5, '/', false, true}),
                         [](const auto& info) {
                             const HandMadeArray& a = info.param;
                             return std::to_string(a.axes) + "axes_" +
                                    (a.separator == '/' ? "slash" : "dot") +
                                    (a.big_endian ? "_big" : "_little") +
                                    (a.zlib ? "_zlib" : "_raw");
                         });

TEST(OmeZarrGroup, ReadsScaleOfEachLevelAndTheWholeMultiscale) {
    ScratchDir dir;
    fs::path group = dir.path() / "image.zarr";
    write_hand_made(group / "s0", {});
    write_hand_made(group / "s1", {});
    write_file((group / ".zgroup").string(), "{\"zarr_format\": 2}");
    write_file((group / ".zattrs").string(), R"({"multiscales": [{"version": "0.4",
        "axes": [{"name": "z", "type": "space", "unit": "micrometer"},
                 {"name": "y", "type": "space"}, {"name": "x", "type": "space"}],
        "datasets": [
          {"path": "s0", "coordinateTransformations": [{"type": "scale", "scale": [3, 2, 1]},
                                                        {"type": "translation",
                                                         "translation": [9, 9, 9]}]},
          {"path": "s1", "coordinateTransformations": [{"type": "scale", "scale": [6, 4, 2]}]}],
        "coordinateTransformations": [{"type": "scale", "scale": [0.5, 0.5, 0.25]}]}]})");
    Volume level0 = read_volume(group.string());
    EXPECT_EQ(level0.spacing(), (Vec3f{0.25f, 1.f, 1.5f}));
    EXPECT_EQ(level0.value(5, 4, 1), 1045.f);
    // The multiscale's scale applies after the dataset's translation (OME-NGFF 0.4):
    // x = 9 * 0.25, y = 9 * 0.5, z = 9 * 0.5.
    ASSERT_TRUE(level0.orientation());
    EXPECT_EQ(level0.orientation()->origin, (Vec3d{2.25, 4.5, 4.5}));
    EXPECT_EQ(level0.orientation()->axes, Orientation{}.axes);
    EXPECT_FALSE(level0.orientation()->patient);
    Volume level1 = read_volume((group / "s1").string());
    EXPECT_EQ(level1.spacing(), (Vec3f{0.5f, 2.f, 3.f}));
    EXPECT_FALSE(level1.orientation());  // no translation: nowhere in particular
    EXPECT_EQ(ZarrStore::open(group.string()).levels(), 2);
}

struct MalformedCase {
    const char* name;
    const char* zarray;  // "" keeps the hand-made one
    const char* zattrs;  // written as the array's .zattrs unless null
    const char* problem;
};

class MalformedZarr : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedZarr, GivesAOneLineErrorNamingTheFile) {
    const MalformedCase& c = GetParam();
    ScratchDir dir;
    fs::path folder = dir.path() / "bad.zarr";
    write_hand_made(folder, {});
    std::string zarray = read_file((folder / ".zarray").string());
    std::string file = ".zarray";
    if (*c.zarray) {
        // Each case replaces one member of the good .zarray (or all of it).
        std::string edit = c.zarray;
        std::string key = edit.substr(0, edit.find(':') + 1);
        std::size_t at = zarray.find(key);
        if (edit.front() != '"' || at == std::string::npos) {
            zarray = edit;
        } else {
            std::size_t end = zarray.find(", \"", at);
            if (end == std::string::npos) end = zarray.size() - 1;
            zarray.replace(at, end - at, edit);
        }
        write_file((folder / ".zarray").string(), zarray);
    }
    if (c.zattrs) {
        write_file((folder / ".zattrs").string(), c.zattrs);
        file = ".zattrs";
    }
    expect_one_line_error([&] { read_volume(folder.string()); }, (folder / file).string(),
                          c.problem);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedZarr,
    ::testing::Values(
        MalformedCase{"NotJson", "{\"zarr_format\": 2, ", nullptr, "malformed JSON"},
        MalformedCase{"NotAnObject", "[2]", nullptr, "not a JSON object"},
        MalformedCase{"ZarrFormat3", "\"zarr_format\": 3", nullptr, "zarr_format '3'"},
        MalformedCase{"Float64", "\"dtype\": \"<f8\"", nullptr,
                      "dtype '<f8' is not read"},
        MalformedCase{"TwoBytesNoOrder", "\"dtype\": \"|u2\"", nullptr, "dtype"},
        MalformedCase{"Structured", "\"dtype\": [[\"a\", \"<u2\"]]", nullptr, "dtype"},
        MalformedCase{"FortranOrder", "\"order\": \"F\"", nullptr,
                      "order 'F' is not read"},
        MalformedCase{"Filters", "\"filters\": [{\"id\": \"delta\"}]", nullptr,
                      "filters"},
        MalformedCase{"Lzma", "\"compressor\": {\"id\": \"lzma\"}", nullptr,
                      "compressor 'lzma' is not read"},
        MalformedCase{"ZeroShape", "\"shape\": [0, 5, 6]", nullptr,
                      "not a positive integer"},
        MalformedCase{"ShapeNotList", "\"shape\": 7", nullptr, "\"shape\" is missing"},
        MalformedCase{"AxesDiffer", "\"shape\": [5, 6]", nullptr, "axes"},
        MalformedCase{"FourDeep", "\"shape\": [2, 3, 5, 6]", nullptr, "axes"},
        MalformedCase{"Channels",
                      "{\"zarr_format\": 2, \"shape\": [2, 3, 5, 6], \"chunks\": "
                      "[1, 2, 4, 4], \"dtype\": \"<u2\", \"order\": \"C\"}",
                      nullptr, "axis 0 has size 2"},
        MalformedCase{"FillTooLarge", "\"fill_value\": 70000", nullptr,
                      "fill_value '70000'"},
        MalformedCase{"Separator", "\"filters\": null, \"dimension_separator\": \"-\"",
                      nullptr, "dimension_separator"},
        MalformedCase{"HugeChunks", "\"chunks\": [100000, 100000, 100000]", nullptr,
                      "memory budget"},
        MalformedCase{"RangesTooShort", "",
                      R"({"volvis": {"chunk_min": [1], "chunk_max": [2]}})",
                      "\"volvis\".\"chunk_min\" is not a list of 8 values"},
        MalformedCase{
            "RangesBackwards", "",
            R"({"volvis": {"chunk_min": [3,0,0,0,0,0,0,0], "chunk_max": [2,0,0,0,0,0,0,0]}})",
            "range of chunk 0"},
        MalformedCase{
            "RangeBeyondFloat", "",
            R"({"volvis": {"chunk_min": [0,0,0,0,0,0,0,0], "chunk_max": [1e300,0,0,0,0,0,0,0]}})",
            "range of chunk 0"},
        MalformedCase{"FloatFillBeyondFloat",
                      "{\"zarr_format\": 2, \"shape\": [3, 5, 6], \"chunks\": [2, 4, 4], "
                      "\"dtype\": \"<f4\", \"fill_value\": 1e300, \"order\": \"C\"}",
                      nullptr, "fill_value '1e+300' does not fit float32"},
        MalformedCase{"ZattrsNotJson", "", "{", "malformed JSON"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MalformedZarr, GroupsWithoutImagesOrWithPathsOutOfThem) {
    ScratchDir dir;
    fs::path group = dir.path() / "g.zarr";
    write_hand_made(dir.path() / "outside", {});
    fs::create_directories(group);
    write_file((group / ".zgroup").string(), "{\"zarr_format\": 2}");
    expect_one_line_error([&] { read_volume(group.string()); }, group.string(),
                          "no .zattrs");
    std::string zattrs = (group / ".zattrs").string();
    write_file(zattrs, "{\"other\": 1}");
    expect_one_line_error([&] { read_volume(group.string()); }, zattrs,
                          "no \"multiscales\"");
    write_file(zattrs, R"({"multiscales": [{"datasets": [{"path": "../outside"}]}]})");
    expect_one_line_error([&] { read_volume(group.string()); }, zattrs, "dataset path");
    write_file(zattrs, R"({"multiscales": [{"datasets": [{"path": "none"}]}]})");
    expect_one_line_error([&] { read_volume(group.string()); }, zattrs, "has no .zarray");
    write_file(zattrs, R"({"multiscales": [{"datasets": [{"path": "0",
        "coordinateTransformations": [{"type": "scale", "scale": [1, -1, 1]}]}]}]})");
    write_hand_made(group / "0", {});
    expect_one_line_error([&] { read_volume(group.string()); }, zattrs, "scale '-1'");
    write_file(zattrs, R"({"multiscales": [{"datasets": [{"path": "0",
        "coordinateTransformations": [{"type": "scale", "scale": [1, 1e30, 1]}]}],
        "coordinateTransformations": [{"type": "scale", "scale": [1, 1e30, 1]}]}]})");
    expect_one_line_error([&] { read_volume(group.string()); }, zattrs, "out of range");
    expect_one_line_error([&] { read_volume(dir.file("missing.zarr")); }, "missing.zarr",
                          "no such file");
    write_file(dir.file("file.zarr"), "{}");
    expect_one_line_error([&] { read_volume(dir.file("file.zarr")); }, "file.zarr",
                          "is not a folder");
}

TEST(CorruptZarrChunks, GiveOneLineErrorsNamingTheChunk) {
    ScratchDir dir;
    fs::path raw = dir.path() / "raw.zarr";
    write_hand_made(raw, {});
    std::string chunk = (raw / "0.0.0").string();
    std::string bytes = read_file(chunk);
    write_file(chunk, bytes.substr(0, 10));
    expect_one_line_error([&] { read_volume(raw.string()); }, chunk, "truncated");
    write_file(chunk, bytes + "x");
    expect_one_line_error([&] { read_volume(raw.string()); }, chunk, "holds 65 bytes");
    fs::remove(chunk);
    fs::create_directory(chunk);
    expect_one_line_error([&] { read_volume(raw.string()); }, chunk, "is a folder");

    fs::path zlib = dir.path() / "zlib.zarr";
    write_hand_made(zlib, {3, '.', false, true});
    chunk = (zlib / "0.1.0").string();
    bytes = read_file(chunk);
    write_file(chunk, bytes.substr(0, bytes.size() / 2));
    expect_one_line_error([&] { read_volume(zlib.string()); }, chunk, "truncated");
    write_file(chunk, "not deflate data at all");
    expect_one_line_error([&] { read_volume(zlib.string()); }, chunk, "corrupt");

    std::string store = write_store(dir, VoxelType::UInt16, "blosc");
    chunk = store + "/0/0/1/1";
    bytes = read_file(chunk);
    write_file(chunk, bytes.substr(0, bytes.size() / 2));
    expect_one_line_error([&] { read_volume(store); }, chunk, "corrupt blosc");
    write_file(chunk, std::string(40, '\x7f'));
    expect_one_line_error([&] { read_volume(store); }, chunk, "blosc");
}

TEST(OmeZarrReader, HonoursTheMemoryBudget) {
    ScratchDir dir;
    std::string path = write_store(dir, VoxelType::UInt8);
    ReadOptions options;
    options.max_memory = std::uint64_t(kDims.x) * kDims.y * kDims.z - 1;
    expect_one_line_error([&] { read_volume(path, options); }, path, "memory budget");
    options.max_memory = 64 * 64 * 64 - 1;  // not even a chunk
    expect_one_line_error([&] { ZarrStore::open(path, options); }, ".zarray",
                          "memory budget");
}

TEST(OmeZarrWriter, RefusesExistingOutputsAndStandardOutput) {
    ScratchDir dir;
    Volume volume = analytic_volume(VoxelType::UInt8, {4, 4, 4}, {1, 1, 1});
    fs::create_directory(dir.path() / "empty.ome.zarr");
    expect_one_line_error([&] { write_volume(volume, dir.file("empty.ome.zarr")); },
                          "empty.ome.zarr", "already exists");
    EXPECT_TRUE(fs::is_empty(dir.path() / "empty.ome.zarr"));
    write_file(dir.file("file.ome.zarr"), "keep");
    expect_one_line_error([&] { write_volume(volume, dir.file("file.ome.zarr")); },
                          "file.ome.zarr", "already exists");
    EXPECT_EQ(read_file(dir.file("file.ome.zarr")), "keep");
    WriteOptions to_stdout;
    to_stdout.format = "ome.zarr";
    expect_one_line_error([&] { write_volume(volume, "-", to_stdout); }, "-",
                          "cannot go to standard output");
    WriteOptions lzma;
    lzma.compression = "lzma";
    expect_one_line_error([&] { write_volume(volume, dir.file("new.ome.zarr"), lzma); },
                          "new.ome.zarr", "unknown compression 'lzma'");
    // Nothing but the two inputs above: no store, no temporary folder.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()),
              2);
}

TEST(OmeZarrWriter, TakesAFolderNameWithTrailingSlashes) {
    ScratchDir dir;
    Volume volume = analytic_volume(VoxelType::UInt16, {5, 4, 3}, {1, 1, 1});
    write_volume(volume, dir.file("v.ome.zarr") + "//");
    Volume back = read_volume(dir.file("v.ome.zarr"));
    ASSERT_EQ(back.dims(), volume.dims());
    EXPECT_TRUE(std::equal(volume.data<std::uint16_t>(),
                           volume.data<std::uint16_t>() + volume.voxel_count(),
                           back.data<std::uint16_t>()));
}

TEST(VolumeWriter, RefusesFolderNamesAndChunkCompressionForFileFormats) {
    ScratchDir dir;
    Volume volume = analytic_volume(VoxelType::UInt8, {4, 4, 4}, {1, 1, 1});
    expect_one_line_error([&] { write_volume(volume, dir.file("v.nrrd") + "/"); },
                          "v.nrrd/", "names a folder, but NRRD is written as a file");
    WriteOptions zlib;
    zlib.compression = "zlib";
    expect_one_line_error([&] { write_volume(volume, dir.file("v.mha"), zlib); }, "v.mha",
                          "chunk compression ('zlib') is for OME-Zarr stores");
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace volvis::io
