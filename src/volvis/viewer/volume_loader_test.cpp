#include "volvis/viewer/volume_loader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "test_support.h"
#include "volvis/io/ome_zarr.h"
#include "volvis/volume/phantoms.h"

namespace volvis::viewer {
namespace {

using Outcome = VolumeLoader::Outcome;

// Polls, as the viewer does once a frame, until the load in progress finishes.
Outcome finish(VolumeLoader& loader) {
    Outcome outcome;
    while ((outcome = loader.poll()) == Outcome::None)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return outcome;
}

TEST(VolumeLoader, AFailedLoadKeepsTheOpenVolumeAndSaysWhy) {
    testing::ScratchDir dir;
    std::string truncated = dir.file("cut.nrrd");
    testing::write_file(truncated,
                        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: "
                        "raw\n\n0123456789");
    VolumeLoader loader;
    EXPECT_EQ(loader.poll(), Outcome::None);
    ASSERT_TRUE(loader.start("builtin:sphere:8", {}));
    EXPECT_EQ(finish(loader), Outcome::Opened);
    ASSERT_TRUE(loader.open());
    const FrameCache* sphere = loader.open()->frames.get();
    for (const std::string& bad : {truncated, dir.file("missing.nrrd")}) {
        ASSERT_TRUE(loader.start(bad, {}));
        EXPECT_TRUE(loader.loading());
        EXPECT_EQ(finish(loader), Outcome::Failed);
        EXPECT_FALSE(loader.loading());
        EXPECT_EQ(loader.error().rfind(bad + ": ", 0), 0u) << loader.error();
        EXPECT_EQ(loader.error().find('\n'), std::string::npos) << loader.error();
        ASSERT_TRUE(loader.open());
        EXPECT_EQ(loader.open()->name, "builtin:sphere:8");
        EXPECT_EQ(loader.open()->frames.get(), sphere);
    }
    ASSERT_TRUE(loader.start("builtin:sphere:4", {}));
    EXPECT_EQ(finish(loader), Outcome::Opened);
    EXPECT_EQ(loader.open()->name, "builtin:sphere:4");
}

TEST(VolumeLoader, OneLoadAtATime) {
    VolumeLoader loader;
    ASSERT_TRUE(loader.start("builtin:sphere:8", {}));
    EXPECT_FALSE(loader.start("builtin:sphere:4", {}));
    EXPECT_EQ(loader.loading_name(), "builtin:sphere:8");
    EXPECT_EQ(finish(loader), Outcome::Opened);
    EXPECT_EQ(loader.open()->name, "builtin:sphere:8");
}

TEST(VolumeLoader, ALargeStoreShowsItsPreviewLevelUntilTheFullResolutionLoads) {
    testing::ScratchDir dir;
    const std::string store = dir.file("sphere.ome.zarr");
    io::write_ome_zarr(make_sphere(128), store, {});  // levels of 128^3 and 64^3
    VolumeLoader loader(64 * 64 * 64);
    ASSERT_TRUE(loader.start(store, {}));
    EXPECT_EQ(finish(loader), Outcome::Opened);
    EXPECT_FALSE(loader.open()->full_resolution);
    EXPECT_EQ(loader.open()->frames->volume().dims(), (Vec3i{64, 64, 64}));
    EXPECT_EQ(loader.open()->histogram.total(), 64u * 64u * 64u);
    const FrameCache* preview = loader.open()->frames.get();
    EXPECT_FALSE(loader.start("builtin:sphere:4", {}));  // still loading
    EXPECT_EQ(finish(loader), Outcome::Refined);
    EXPECT_FALSE(loader.loading());
    EXPECT_TRUE(loader.open()->full_resolution);
    EXPECT_EQ(loader.open()->frames->volume().dims(), (Vec3i{128, 128, 128}));
    // The drag renders the preview level from now on; the statistics stay the preview's.
    EXPECT_EQ(loader.open()->coarse_frames.get(), preview);
    EXPECT_EQ(loader.open()->histogram.total(), 64u * 64u * 64u);
    EXPECT_EQ(loader.open()->world_extent, (Vec3f{127.f, 127.f, 127.f}));
}

}  // namespace
}  // namespace volvis::viewer
