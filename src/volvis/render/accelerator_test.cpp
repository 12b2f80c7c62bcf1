#include "volvis/render/accelerator.h"

#include <gtest/gtest.h>

#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

// The shaded modes' gradients hold no gradient per voxel: a field of float gradients
// would hold 12 bytes a voxel, six times this 16-bit volume.
TEST(Accelerator, GradientsHoldFewerThanTwoBytesAVoxel) {
    const Vec3i dims{64, 64, 64};
    auto volume = std::make_shared<Volume>(dims, VoxelType::UInt16);
    for (std::size_t i = 0; i < volume->voxel_count(); ++i)
        volume->data<std::uint16_t>()[i] = std::uint16_t(i * 2654435761u >> 20);
    volume->update_range();
    Accelerator accelerator(volume);
    EXPECT_EQ(accelerator.gradient_bytes(), 0u);
    for (RenderMode mode : {RenderMode::Composite, RenderMode::Isosurface,
                            RenderMode::TransferFunction2D}) {
        Scene scene;
        scene.mode = mode;
        scene.shading.model = ShadingModel::Phong;
        scene.iso.value = 1000.f;
        accelerator.prepare(scene);
        ASSERT_NE(accelerator.gradients(), nullptr);
        EXPECT_GT(accelerator.gradients()->max_magnitude(), 0.f);
        EXPECT_LT(accelerator.gradient_bytes(), 2 * volume->voxel_count());
    }
}

}  // namespace
}  // namespace volvis
