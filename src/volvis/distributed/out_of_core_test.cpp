// Out-of-core rendering: a volume rendered part by part within a memory budget gives the
// image of the whole volume in memory, byte for byte, and reads no part a frame cannot
// see.
#include "volvis/distributed/out_of_core.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "volvis/distributed/part.h"
#include "volvis/io/volume_io.h"
#include "volvis/scene/resolve_scene.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/util/error.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis::distributed {
namespace {

using testing::ScratchDir;

// A CT-like head as 16-bit voxels with values up to 4000, written raw (by offsets).
struct StoredVolume {
    ScratchDir dir;
    Volume volume;
    std::string path;
    std::unique_ptr<const BrickSource> source() const {
        return std::make_unique<RawBrickSource>(path, *io::raw_source(path, {}),
                                                io::ReadOptions{});
    }
};

std::unique_ptr<StoredVolume> stored_ct(int n, VoxelType type = VoxelType::UInt16) {
    auto s = std::make_unique<StoredVolume>();
    const Volume ct = make_ct_like(n);
    s->volume = Volume(ct.dims(), type, {1.f, 1.f, 1.25f});
    for (std::size_t i = 0; i < ct.voxel_count(); ++i)
        visit_voxel_type(type, [&](auto t) {
            s->volume.data<decltype(t)>()[i] =
                decltype(t)(ct.data<std::uint8_t>()[i] * 15);
        });
    s->volume.update_range();
    s->path = s->dir.file("ct.nrrd");
    io::write_volume(s->volume, s->path);
    return s;
}

// A budget of a quarter of the 48^3 volume's 221 KB: parts of about 10^3 voxels with
// their ghosts (184 of them), a few in the cache at a time.
constexpr std::uint64_t kBudget = 48 * 48 * 48 * 2 / 4;

std::vector<std::uint8_t> in_memory(const Volume& volume, const Scene& scene) {
    return render(std::make_shared<const Volume>(volume), scene)
        .to_rgba8(scene.image.background);
}

// How two images of the same size differ.
struct Difference {
    int bytes = 0, largest = 0;
};
Difference difference(const std::vector<std::uint8_t>& a,
                      const std::vector<std::uint8_t>& b) {
    EXPECT_EQ(a.size(), b.size());
    Difference d;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        if (a[i] != b[i])
            ++d.bytes, d.largest = std::max(d.largest, std::abs(a[i] - b[i]));
    return d;
}

struct Case {
    const char* name;
    RenderMode mode;
    ShadingModel shading = ShadingModel::None;
    Interpolation interpolation = Interpolation::Linear;
    bool preintegration = false;
};

// Every mode, filters and shading, both projections, jitter on and off, early
// termination on: the parts' image is the whole volume's, byte for byte without jitter.
TEST(OutOfCore, RendersTheImageOfTheVolumeInMemory) {
    const auto stored = stored_ct(48);
    const Case cases[] = {
        {"slicer", RenderMode::Slicer},
        {"mip", RenderMode::Mip},
        {"mip-cubic", RenderMode::Mip, ShadingModel::None, Interpolation::Cubic},
        {"composite", RenderMode::Composite},
        {"composite-nearest", RenderMode::Composite, ShadingModel::None,
         Interpolation::Nearest},
        {"composite-phong", RenderMode::Composite, ShadingModel::Phong},
        {"composite-gooch-cubic", RenderMode::Composite, ShadingModel::Gooch,
         Interpolation::Cubic},
        {"composite-preintegrated", RenderMode::Composite, ShadingModel::None,
         Interpolation::Linear, true},
        {"composite-phong-preintegrated", RenderMode::Composite, ShadingModel::Phong,
         Interpolation::Linear, true},
        {"iso", RenderMode::Isosurface, ShadingModel::Phong},
        {"tf2d", RenderMode::TransferFunction2D},
    };
    OutOfCoreVolume ooc(stored->source(), kBudget, 4);
    EXPECT_GE(ooc.part_count(), 100);
    EXPECT_EQ(ooc.range().min, stored->volume.range().min);
    EXPECT_EQ(ooc.range().max, stored->volume.range().max);
    for (const Case& c : cases)
        for (Projection projection : {Projection::Orthographic, Projection::Perspective})
            for (bool jitter : {false, true}) {
                SCOPED_TRACE(::testing::Message()
                             << c.name << " perspective "
                             << (projection == Projection::Perspective) << " jitter "
                             << jitter);
                Scene scene;
                scene.mode = c.mode;
                scene.shading.model = c.shading;
                scene.sampling.interpolation = c.interpolation;
                scene.sampling.jitter = jitter;
                scene.sampling.preintegration = c.preintegration;
                scene.transfer_function = ct_transfer_function(600.f, 1500.f, 3825.f);
                scene.iso.value = 1500.f;
                scene.view.projection = projection;
                scene.view.azimuth = 37.f;
                scene.view.elevation = 21.f;
                scene.image.width = scene.image.height = 64;
                const Scene resolved = ooc.resolve(scene);
                const Difference d =
                    difference(ooc.render(resolved).to_rgba8(scene.image.background),
                               in_memory(stored->volume, scene));
                if (!jitter) {
                    EXPECT_EQ(d.bytes, 0) << "by up to " << d.largest;
                } else {
                    // A part finds its first jittered sample from where its ray enters
                    // it, which can put the samples an ulp from the whole's.
                    EXPECT_LE(d.bytes, 8) << "by up to " << d.largest;
                    EXPECT_LE(d.largest, 3) << d.bytes << " bytes";
                }
            }
}

// With the parts that the transfer function leaves empty and those behind opaque
// pixels never read, and a cache too small for all parts, the image stays the same.
TEST(OutOfCore, ReadsOnlyThePartsAFrameCanSee) {
    const auto stored = stored_ct(48);
    OutOfCoreVolume ooc(stored->source(), kBudget, 4);
    Scene scene;
    scene.mode = RenderMode::Composite;
    scene.image.width = scene.image.height = 64;
    // Only the bone (values above 3000) is visible, and it is opaque.
    scene.transfer_function = TransferFunction1D(
        {{0.f, {0, 0, 0, 0}}, {3000.f, {0, 0, 0, 0}}, {3001.f, {1, 1, 1, 1}}});
    const Scene resolved = ooc.resolve(scene);
    OutOfCoreStats stats;
    const std::vector<std::uint8_t> image =
        ooc.render(resolved, {}, &stats).to_rgba8(scene.image.background);
    EXPECT_EQ(image, in_memory(stored->volume, scene));
    EXPECT_GT(stats.empty, 0);
    EXPECT_EQ(stats.rendered + stats.empty + stats.occluded, stats.parts);
    EXPECT_LE(ooc.cached_bytes(), kBudget);
    // An opaque transfer function: the parts behind the first layer are never read.
    scene.transfer_function =
        TransferFunction1D({{0.f, {1, 1, 1, 1}}, {4000.f, {1, 1, 1, 1}}});
    const Scene opaque = ooc.resolve(scene);
    EXPECT_EQ(ooc.render(opaque, {}, &stats).to_rgba8(scene.image.background),
              in_memory(stored->volume, scene));
    EXPECT_GT(stats.occluded, 0);
}

// A slab of matter (z below 30) under clear voxels, seen straight down from an eye at a
// whole z, so that every sample lies on a slice of voxels and the part below the cut at
// z = 32 takes its first sample on that face, which is also a face of its 4^3 bricks.
// The brick leap there must stop at the next sample: each ray composites the slab's 30
// samples, 1 - (1 - a)^30 of opacity, out of core as in memory.
TEST(OutOfCore, APartWhoseFirstSampleLiesOnABrickFaceTakesTheSamplesBehindIt) {
    ScratchDir dir;
    Volume slab({16, 16, 64}, VoxelType::UInt8, {1.f, 1.f, 1.f});
    for (int z = 0; z < 30; ++z)
        for (int i = 0; i < 16 * 16; ++i) slab.data<std::uint8_t>()[z * 256 + i] = 200;
    slab.update_range();
    const std::string path = dir.file("slab.nrrd");
    io::write_volume(slab, path);
    OutOfCoreVolume ooc(std::make_unique<RawBrickSource>(path, *io::raw_source(path, {}),
                                                         io::ReadOptions{}),
                        slab.bytes().size() * 2, 2);
    ASSERT_GE(ooc.part_count(), 2);
    const float a = 0.1f;
    Scene scene;
    scene.mode = RenderMode::Composite;
    scene.shading.model = ShadingModel::None;
    scene.sampling.preintegration = false;
    scene.sampling.early_termination = 1.f;
    scene.transfer_function = TransferFunction1D({{0.f, {0, 0, 0, 0}},
                                                  {100.f, {0, 0, 0, 0}},
                                                  {101.f, {1, 1, 1, a}},
                                                  {200.f, {1, 1, 1, a}}});
    scene.view.look_at = LookAt{{7.5f, 7.5f, 100.f}, {7.5f, 7.5f, 0.f}, {0.f, 1.f, 0.f}};
    scene.view.zoom = 4.f;  // the 8 x 8 pixels span 16.8 voxels
    scene.image.width = scene.image.height = 8;
    const Scene resolved = ooc.resolve(scene);
    const Image parts = ooc.render(resolved);
    const Image whole = render(std::make_shared<const Volume>(slab), scene);
    const float expected = 1.f - std::pow(1.f - a, 30.f);
    for (int y = 1; y < 7; ++y)
        for (int x = 1; x < 7; ++x) {
            EXPECT_NEAR(whole.at(x, y).a, expected, 1e-5f) << x << ", " << y;
            EXPECT_NEAR(parts.at(x, y).a, expected, 1e-5f) << x << ", " << y;
        }
    EXPECT_EQ(parts.to_rgba8(scene.image.background),
              whole.to_rgba8(scene.image.background));
}

// With a budget that holds the whole volume, a second frame reads nothing; once the cache
// is dropped a frame reads every part again, and still gives the same image.
TEST(OutOfCore, ReadsEveryPartAgainOnceTheCacheIsDropped) {
    const auto stored = stored_ct(48);
    const std::uint64_t volume_bytes = stored->volume.bytes().size();
    OutOfCoreVolume ooc(stored->source(), 4 * volume_bytes, 4);
    ASSERT_GE(ooc.part_count(), 2);
    Scene scene;
    scene.mode = RenderMode::Mip;
    scene.view.azimuth = 30.f;
    scene.image.width = scene.image.height = 64;
    const Scene resolved = ooc.resolve(scene);
    const std::vector<std::uint8_t> expected = in_memory(stored->volume, scene);
    OutOfCoreStats stats;
    ooc.render(resolved, {}, &stats);
    EXPECT_EQ(stats.rendered, stats.parts);  // MIP skips no part
    EXPECT_EQ(ooc.render(resolved, {}, &stats).to_rgba8(scene.image.background),
              expected);
    EXPECT_EQ(stats.loaded, 0);
    EXPECT_EQ(stats.bytes_read, 0u);

    ooc.drop_cached_parts();
    EXPECT_EQ(ooc.cached_bytes(), 0u);
    EXPECT_EQ(ooc.render(resolved, {}, &stats).to_rgba8(scene.image.background),
              expected);
    EXPECT_EQ(stats.loaded, stats.parts);
    // Every voxel once, and the ghost layers between the parts again.
    EXPECT_GE(stats.bytes_read, volume_bytes);
    EXPECT_LT(stats.bytes_read, 2 * volume_bytes);
}

// From an OME-Zarr store, whose chunk ranges tell the parts' ranges without reading
// them: the same images, and a part whose chunks are gone is never needed where they
// hold nothing visible.
TEST(OutOfCore, RendersAZarrStoreChunkByChunk) {
    const auto stored = stored_ct(48);
    const std::string store = stored->dir.file("ct.ome.zarr");
    io::write_volume(stored->volume, store);
    OutOfCoreVolume ooc(std::make_unique<ZarrBrickSource>(store, io::ReadOptions{}),
                        kBudget, 4);
    EXPECT_EQ(ooc.range().min, stored->volume.range().min);
    EXPECT_EQ(ooc.range().max, stored->volume.range().max);
    for (RenderMode mode :
         {RenderMode::Mip, RenderMode::Composite, RenderMode::Isosurface}) {
        Scene scene;
        scene.mode = mode;
        scene.shading.model = ShadingModel::Phong;
        scene.transfer_function = ct_transfer_function(600.f, 1500.f, 3825.f);
        scene.iso.value = 1500.f;
        scene.view.azimuth = 200.f;
        scene.view.elevation = -30.f;
        scene.image.width = scene.image.height = 64;
        const Difference d =
            difference(ooc.render(ooc.resolve(scene)).to_rgba8(scene.image.background),
                       in_memory(stored->volume, scene));
        EXPECT_EQ(d.bytes, 0) << to_string(mode) << ": by up to " << d.largest;
    }
}

// A file in a patient's frame (axial slices stored as coronal ones: LIP) is viewed from
// anterior, superior up, as in memory: the same look-at, the same image.
TEST(OutOfCore, AnOrientedFileGetsTheViewItGetsInMemory) {
    const auto stored = stored_ct(48);
    Orientation coronal;
    coronal.axes = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}};
    coronal.origin = {-30, 12.5, 40};
    stored->volume.set_orientation(coronal);
    io::write_volume(stored->volume, stored->path);  // NRRD keeps it
    OutOfCoreVolume ooc(stored->source(), kBudget, 4);
    EXPECT_EQ(ooc.orientation(), coronal);
    Scene scene;
    scene.mode = RenderMode::Composite;
    scene.transfer_function = ct_transfer_function(600.f, 1500.f, 3825.f);
    scene.view.azimuth = 30.f;
    scene.image.width = scene.image.height = 64;
    const Scene resolved = ooc.resolve(scene);
    const Scene in_memory_resolved = resolve_scene(scene, stored->volume);
    ASSERT_TRUE(
        in_memory_resolved.view.look_at);  // the patient's orbit, not the volume's
    EXPECT_EQ(resolved.view, in_memory_resolved.view);
    const Difference d = difference(ooc.render(resolved).to_rgba8(scene.image.background),
                                    in_memory(stored->volume, scene));
    EXPECT_EQ(d.bytes, 0) << "by up to " << d.largest;
}

// An OME-Zarr store's translation is its origin, in a frame without patient axes: no
// anatomical view, as in memory.
TEST(OutOfCore, AZarrStoreKeepsItsOriginAndTheVolumesView) {
    const auto stored = stored_ct(24);
    Orientation placed;
    placed.origin = {5, -7, 9.5};
    stored->volume.set_orientation(placed);
    const std::string store = stored->dir.file("ct.ome.zarr");
    io::write_volume(stored->volume, store);
    OutOfCoreVolume ooc(std::make_unique<ZarrBrickSource>(store, io::ReadOptions{}),
                        kBudget, 4);
    ASSERT_TRUE(ooc.orientation());
    EXPECT_EQ(ooc.orientation()->origin, placed.origin);
    EXPECT_FALSE(ooc.orientation()->patient);
    EXPECT_EQ(ooc.resolve(Scene{}).view, ViewSettings{});
}

TEST(OutOfCore, RefusesABudgetTooSmallForAnyPart) {
    const auto stored = stored_ct(24);
    EXPECT_THROW(OutOfCoreVolume(stored->source(), 1000, 4), Error);
}

}  // namespace
}  // namespace volvis::distributed
