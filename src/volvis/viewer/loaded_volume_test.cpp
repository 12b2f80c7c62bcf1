#include "volvis/viewer/loaded_volume.h"

#include <gtest/gtest.h>

#include "volvis/util/error.h"

namespace volvis::viewer {
namespace {

TEST(LoadedVolume, ReadsABuiltinAndDerivesItsHistograms) {
    LoadedVolume loaded = load_volume("builtin:sphere:16", {});
    EXPECT_EQ(loaded.name, "builtin:sphere:16");
    EXPECT_EQ(loaded.frames->volume().dims(), (Vec3i{16, 16, 16}));
    EXPECT_EQ(loaded.histogram.bin_count(), kHistogramBins);
    EXPECT_EQ(loaded.histogram.total(), loaded.frames->volume().voxel_count());
    EXPECT_EQ(loaded.joint_histogram.gradient_bins(), kJointGradientBins);
    EXPECT_FLOAT_EQ(loaded.joint_histogram.max_gradient(),
                    loaded.frames->accelerator().gradients()->max_magnitude());
}

TEST(LoadedVolume, DerivesTheDataDrivenPresets) {
    LoadedVolume loaded = load_volume("builtin:ct-like:24", {});
    const DataDrivenPresets expected = data_driven_presets(loaded.frames->volume());
    EXPECT_EQ(loaded.presets.defaults.transfer_function,
              expected.defaults.transfer_function);
    EXPECT_EQ(loaded.presets.defaults.isovalue, expected.defaults.isovalue);
    EXPECT_EQ(loaded.presets.boundaries, expected.boundaries);
}

TEST(LoadedVolume, NonFiniteVoxelsAreMadeFiniteForRendering) {
    // Voxels NaN, 1, +inf, 2, -inf, 3, NaN, 4.
    LoadedVolume loaded =
        load_volume(VOLVIS_SOURCE_DIR "/fuzz/regressions/nan-inf-voxels.nrrd", {});
    const float* voxels = loaded.frames->volume().data<float>();
    const float expected[] = {1.f, 1.f, 4.f, 2.f, 1.f, 3.f, 1.f, 4.f};
    for (int i = 0; i < 8; ++i) EXPECT_EQ(voxels[i], expected[i]) << i;
}

TEST(LoadedVolume, ErrorsAreReadVolumesErrors) {
    EXPECT_THROW(load_volume("/no/such/volume.nrrd", {}), Error);
}

}  // namespace
}  // namespace volvis::viewer
