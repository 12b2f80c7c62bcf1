#include "volvis/viewer/volume_loader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "test_support.h"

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

}  // namespace
}  // namespace volvis::viewer
