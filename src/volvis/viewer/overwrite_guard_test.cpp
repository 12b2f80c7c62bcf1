#include "volvis/viewer/overwrite_guard.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace volvis::viewer {
namespace {

using testing::ScratchDir;

TEST(OverwriteGuard, ANewFileIsSavedAtOnce) {
    ScratchDir dir;
    OverwriteGuard guard;
    EXPECT_TRUE(guard.allow(dir.file("scene.json")));
    EXPECT_TRUE(guard.allow(dir.file("scene.json")));
}

TEST(OverwriteGuard, AnExistingFileTakesASecondRequestInARow) {
    ScratchDir dir;
    std::string scene = dir.file("scene.json"), shot = dir.file("shot.png");
    testing::write_file(scene, "{}");
    testing::write_file(shot, "png");
    OverwriteGuard guard;
    EXPECT_FALSE(guard.allow(scene));
    EXPECT_EQ(guard.warning(), scene + " exists: save again to replace it");
    EXPECT_TRUE(guard.allow(scene));
    // Each replacement is confirmed on its own...
    EXPECT_FALSE(guard.allow(scene));
    // ...and a request for another file in between starts over.
    EXPECT_FALSE(guard.allow(shot));
    EXPECT_FALSE(guard.allow(scene));
    EXPECT_TRUE(guard.allow(scene));
}

}  // namespace
}  // namespace volvis::viewer
