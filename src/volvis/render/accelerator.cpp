#include "volvis/render/accelerator.h"

#include "volvis/render/brick_classification.h"
#include "volvis/render/shading.h"
#include "volvis/util/cpu_caches.h"

namespace volvis {

namespace {

FilterTaps taps_of(const Scene& scene) {
    return scene.sampling.interpolation == Interpolation::Cubic ? FilterTaps::Cubic
                                                                : FilterTaps::Corners;
}

std::size_t grid_slot(const Scene& scene) {
    return 2 * std::size_t(taps_of(scene)) +
           (brick_size_for(scene) == MinMaxGrid::kCoarseBrick ? 1 : 0);
}

}  // namespace

Accelerator::Accelerator(std::shared_ptr<const Volume> volume, VoxelPairsPolicy pairs)
    : volume_(std::move(volume)), pairs_policy_(pairs) {}

bool mode_uses_gradients(const Scene& scene) {
    switch (scene.mode) {
        case RenderMode::Composite:
        case RenderMode::Isosurface:
            return needs_gradient(scene.shading);
        case RenderMode::TransferFunction2D:
            return true;
        default:
            return false;
    }
}

bool mip_uses_voxel_pairs(const Scene& scene, const Volume& volume) {
    return scene.mode == RenderMode::Mip &&
           scene.sampling.interpolation == Interpolation::Linear &&
           VoxelPairs::possible_for(volume) &&
           VoxelPairs::bytes_for(volume) <= std::size_t(kLastLevelCacheBytes);
}

bool Accelerator::uses_voxel_pairs(const Scene& scene) const {
    return pairs_policy_ == VoxelPairsPolicy::WhereTheyPay &&
           mip_uses_voxel_pairs(scene, *volume_);
}

const VoxelPairs* Accelerator::voxel_pairs(const Scene& scene) const {
    return uses_voxel_pairs(scene) ? pairs_.get() : nullptr;
}

std::shared_ptr<const MinMaxGrid> Accelerator::min_max_grid(const Scene& scene) const {
    const std::shared_ptr<const MinMaxGrid>& grid = grids_[grid_slot(scene)];
    if (grid && taps_of(scene) == FilterTaps::Cubic &&
        grid->cubic_a() != scene.sampling.cubic_a)
        return nullptr;
    return grid;
}

bool Accelerator::prepared_for(const Scene& scene) const {
    return (!mode_uses_gradients(scene) || gradients_) && min_max_grid(scene) &&
           (!uses_voxel_pairs(scene) || pairs_);
}

const GradientField& Accelerator::prepare_gradients() {
    if (!gradients_) gradients_ = std::make_shared<const GradientField>(*volume_);
    return *gradients_;
}

void Accelerator::prepare(const Scene& scene) {
    if (mode_uses_gradients(scene)) prepare_gradients();
    if (!pairs_ && uses_voxel_pairs(scene))
        pairs_ = std::make_shared<const VoxelPairs>(*volume_);
    if (!min_max_grid(scene))
        grids_[grid_slot(scene)] = std::make_shared<const MinMaxGrid>(
            *volume_, taps_of(scene), brick_size_for(scene), scene.sampling.cubic_a);
}

}  // namespace volvis
