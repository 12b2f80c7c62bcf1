#include "volvis/viewer/opening_view.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "volvis/util/error.h"

namespace volvis::viewer {
namespace {

// An 8 x 10 x 6 volume of 0 with a slab of 1 at y = 0, 1 over x = 0 .. 3: a holder on the
// side of the usual view (azimuth 0 looks along +y), covering half its face.
Volume slab_volume(Vec3f spacing = {1.f, 1.f, 1.f}) {
    Volume volume({8, 10, 6}, VoxelType::Float32, spacing);
    float* voxels = volume.data<float>();
    std::fill_n(voxels, volume.voxel_count(), 0.f);
    for (int z = 0; z < 6; ++z)
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x) voxels[x + 8 * (y + 10 * z)] = 1.f;
    volume.update_range();
    return volume;
}

// Clear at 0, opacity 0.5 at 1.
const TransferFunction1D kHalfOpaque({{0.f, {1.f, 1.f, 1.f, 0.f}},
                                      {1.f, {1.f, 1.f, 1.f, 0.5f}}});

TEST(OpeningView, TransmittanceToTheCentreIsThatOfTheVoxelsInFront) {
    const Volume volume = slab_volume();
    // Along +y the middle is 5 voxels deep: half the rays cross both slab voxels (0.5^2),
    // half nothing.
    EXPECT_NEAR(transmittance_to_centre(volume, kHalfOpaque, 0), 0.5 * 0.25 + 0.5, 1e-6);
    // Along +x the middle is 4 voxels deep: the 2 of 10 rows of rays at the slab's y
    // cross 4 of its voxels (0.5^4).
    EXPECT_NEAR(transmittance_to_centre(volume, kHalfOpaque, 90), 0.2 * 0.0625 + 0.8,
                1e-6);
    // From the other sides the slab lies behind the middle.
    EXPECT_NEAR(transmittance_to_centre(volume, kHalfOpaque, 180), 1.0, 1e-6);
    EXPECT_NEAR(transmittance_to_centre(volume, kHalfOpaque, 270), 1.0, 1e-6);
    EXPECT_THROW(transmittance_to_centre(volume, kHalfOpaque, 45), Error);
}

TEST(OpeningView, TransmittanceFollowsTheSpacingAlongTheRay) {
    // Voxels twice as deep along y as the smallest spacing: each slab voxel lets
    // 0.5^2 through, as two renderer steps would.
    const Volume volume = slab_volume({1.f, 2.f, 1.f});
    EXPECT_NEAR(transmittance_to_centre(volume, kHalfOpaque, 0), 0.5 * 0.0625 + 0.5,
                1e-6);
    EXPECT_NEAR(transmittance_to_centre(volume, kHalfOpaque, 90), 0.2 * 0.0625 + 0.8,
                1e-6);
}

TEST(OpeningView, LooksFromTheSideWhereNothingLiesInFront) {
    // The slab hides the middle from azimuth 0; 180 and 270 see it clear, and the first
    // of them is taken.
    EXPECT_EQ(opening_view(slab_volume(), kHalfOpaque).azimuth, 180.f);
    // Under kOpeningViewGain better elsewhere: the usual view stays. A slab 0.05 opaque
    // lets 0.9025 of half the rays through from azimuth 0.
    const TransferFunction1D faint(
        {{0.f, {1.f, 1.f, 1.f, 0.f}}, {1.f, {1.f, 1.f, 1.f, 0.05f}}});
    EXPECT_EQ(opening_view(slab_volume(), faint), ViewSettings{});
}

TEST(OpeningView, KeepsTheAnatomicalViewOfAPatientsVolume) {
    Volume volume = slab_volume();
    volume.set_orientation(Orientation{});
    EXPECT_EQ(opening_view(volume, kHalfOpaque), ViewSettings{});
}

}  // namespace
}  // namespace volvis::viewer
