// Float volumes with NaN and infinite voxels, as damaged or masked data holds them: what
// volvis renders of them is defined, free of undefined behaviour (the sanitizer build runs
// this) and made of finite pixels, in every mode, filter and shading.
#include "volvis/volume/finite_voxels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "volvis/render/renderer.h"
#include "volvis/util/error.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(FiniteVoxels, NanAndMinusInfinityBecomeTheLowestValuePlusInfinityTheHighest) {
    Volume v({4, 1, 1}, VoxelType::Float32);
    float* voxels = v.data<float>();
    voxels[0] = kNaN, voxels[1] = -2.f, voxels[2] = INFINITY, voxels[3] = 5.f;
    v.update_range();
    EXPECT_EQ(make_voxels_finite(v), 2u);
    EXPECT_EQ(voxels[0], -2.f);
    EXPECT_EQ(voxels[2], 5.f);
    voxels[1] = -INFINITY;
    EXPECT_EQ(make_voxels_finite(v), 1u);
    EXPECT_EQ(voxels[1], -2.f);
    EXPECT_EQ(v.range().min, -2.f);
    EXPECT_EQ(v.range().max, 5.f);
    EXPECT_EQ(make_voxels_finite(v), 0u);

    Volume all_nan({2, 1, 1}, VoxelType::Float32);
    all_nan.data<float>()[0] = all_nan.data<float>()[1] = kNaN;
    all_nan.update_range();  // no finite voxel: 0 .. 0
    EXPECT_EQ(make_voxels_finite(all_nan), 2u);
    EXPECT_EQ(all_nan.data<float>()[1], 0.f);
}

// The Marschner–Lobb volume with a NaN, a +infinity or a -infinity voxel every 7th voxel,
// and a whole slice of NaN through the middle.
Volume volume_with_nonfinite_voxels() {
    Volume v = make_marschner_lobb(24);
    float* voxels = v.data<float>();
    const float specials[] = {kNaN, INFINITY, -INFINITY};
    for (std::size_t i = 0; i < v.voxel_count(); i += 7) voxels[i] = specials[i % 3];
    std::size_t slice = std::size_t(v.dims().x) * v.dims().y;
    std::fill(voxels + 12 * slice, voxels + 13 * slice, kNaN);
    v.update_range();
    return v;
}

TEST(FiniteVoxels, AVolumeWithNanAndInfiniteVoxelsRendersInEveryModeToFinitePixels) {
    Volume volume = volume_with_nonfinite_voxels();
    ASSERT_GT(make_voxels_finite(volume), volume.voxel_count() / 7);
    FrameCache data(std::make_shared<const Volume>(std::move(volume)));
    for (RenderMode mode : {RenderMode::Slicer, RenderMode::Mip, RenderMode::Composite,
                            RenderMode::Isosurface, RenderMode::TransferFunction2D})
        for (Interpolation filter :
             {Interpolation::Nearest, Interpolation::Linear, Interpolation::Cubic})
            for (ShadingModel shading :
                 {ShadingModel::None, ShadingModel::Phong, ShadingModel::Gooch}) {
                SCOPED_TRACE(str_cat(to_string(mode), " ", to_string(filter), " ",
                                     to_string(shading)));
                Scene scene;
                scene.mode = mode;
                scene.sampling.interpolation = filter;
                scene.sampling.cubic_gradient = filter == Interpolation::Cubic;
                scene.shading.model = shading;
                scene.shading.boundary.enabled = scene.shading.silhouette.enabled = true;
                scene.slicer.use_transfer_function = scene.mip.use_transfer_function =
                    shading != ShadingModel::None;
                scene.view.azimuth = 30.f;
                scene.view.elevation = 20.f;
                scene.image = {32, 32};
                Image image = data.render(scene);
                int drawn = 0;
                for (const Rgba& p : image.pixels()) {
                    ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) &&
                                std::isfinite(p.b) && std::isfinite(p.a))
                        << p.r << " " << p.g << " " << p.b << " " << p.a;
                    ASSERT_GE(p.a, 0.f);
                    ASSERT_LE(p.a, 1.f);
                    drawn += p.a > 0.f;
                }
                EXPECT_GT(drawn, 0) << "the finite voxels were not drawn";
            }
}

}  // namespace
}  // namespace volvis
