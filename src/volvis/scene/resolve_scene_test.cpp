#include "volvis/scene/resolve_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volvis {
namespace {

TEST(ResolveScene, DefaultImageSizeFollowsTheDiagonalInSmallestVoxels) {
    // 1:1:2 voxels: the box is 255 x 255 x 224 in units of the smallest spacing.
    EXPECT_EQ(default_image_size({256, 256, 113}, {1, 1, 2}),
              int(std::ceil(std::sqrt(255.f * 255.f * 2.f + 224.f * 224.f))));
}

}  // namespace
}  // namespace volvis
