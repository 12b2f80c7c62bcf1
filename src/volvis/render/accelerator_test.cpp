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

Scene scene_of(RenderMode mode, Interpolation interpolation) {
    Scene scene;
    scene.mode = mode;
    scene.sampling.interpolation = interpolation;
    return scene;
}

// Tri-linear MIP alone reads its cells from voxel pairs, and only where they fit the
// last-level cache: twice the volume's bytes.
TEST(Accelerator, MakesVoxelPairsForTrilinearMipOfVolumesThatFitTheCache) {
    auto small = std::make_shared<Volume>(Vec3i{32, 24, 16}, VoxelType::UInt16);
    small->update_range();
    Accelerator accelerator(small);
    const Scene mip = scene_of(RenderMode::Mip, Interpolation::Linear);
    EXPECT_FALSE(accelerator.prepared_for(mip));
    accelerator.prepare(mip);
    EXPECT_TRUE(accelerator.prepared_for(mip));
    ASSERT_NE(accelerator.voxel_pairs(mip), nullptr);
    EXPECT_EQ(accelerator.voxel_pair_bytes(), 2 * small->bytes().size());
    for (const Scene& other : {scene_of(RenderMode::Mip, Interpolation::Cubic),
                               scene_of(RenderMode::Mip, Interpolation::Nearest),
                               scene_of(RenderMode::Composite, Interpolation::Linear)}) {
        EXPECT_FALSE(mip_uses_voxel_pairs(other, *small));
        EXPECT_EQ(accelerator.voxel_pairs(other), nullptr);
    }

    // Out-of-core parts make none.
    Accelerator part(small, VoxelPairsPolicy::Never);
    part.prepare(mip);
    EXPECT_TRUE(part.prepared_for(mip));
    EXPECT_EQ(part.voxel_pairs(mip), nullptr);
    EXPECT_EQ(part.voxel_pair_bytes(), 0u);

    // 16 MiB of 16-bit voxels (32 MiB of pairs) fit; one slice more does not.
    EXPECT_TRUE(
        mip_uses_voxel_pairs(mip, Volume(Vec3i{1024, 1024, 8}, VoxelType::UInt16)));
    EXPECT_FALSE(
        mip_uses_voxel_pairs(mip, Volume(Vec3i{1024, 1024, 9}, VoxelType::UInt16)));
    // Neither float voxels nor a single slice or column have pairs.
    EXPECT_FALSE(mip_uses_voxel_pairs(mip, Volume(Vec3i{8, 8, 8}, VoxelType::Float32)));
    EXPECT_FALSE(mip_uses_voxel_pairs(mip, Volume(Vec3i{8, 8, 1}, VoxelType::UInt8)));
    EXPECT_FALSE(mip_uses_voxel_pairs(mip, Volume(Vec3i{1, 8, 8}, VoxelType::UInt8)));
}

}  // namespace
}  // namespace volvis
