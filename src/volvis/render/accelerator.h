// Accelerator: what is derived from a volume once and reused by every frame of it (the
// gradient field, its largest magnitude, the min/max grids of empty-space skipping and
// the voxel pairs of MIP). It is a value the caller owns: prepare() builds what a scene
// needs, and render() only reads it.
#pragma once

#include <array>
#include <memory>

#include "volvis/render/min_max_grid.h"
#include "volvis/sample/gradient_field.h"
#include "volvis/sample/voxel_pairs.h"
#include "volvis/scene/scene.h"
#include "volvis/volume/volume.h"

namespace volvis {

// Whether an accelerator makes VoxelPairs where the scene's mode gains by them
// (mip_uses_voxel_pairs()), or never: the parts of a volume rendered out of core are
// held to a memory budget meant for their voxels, of which the pairs would take twice
// the bytes.
enum class VoxelPairsPolicy { WhereTheyPay, Never };

class Accelerator {
  public:
    explicit Accelerator(std::shared_ptr<const Volume> volume,
                         VoxelPairsPolicy pairs = VoxelPairsPolicy::WhereTheyPay);

    const Volume& volume() const { return *volume_; }
    const std::shared_ptr<const Volume>& shared_volume() const { return volume_; }

    // Builds what frames of `scene` need that is not built yet: the gradient field for
    // the modes that shade or classify by gradient magnitude, the min/max grid of the
    // scene's filter and brick size, the voxel pairs where mip_uses_voxel_pairs(). A
    // tri-cubic grid is kept for the Keys parameter last prepared for: a viewer's slider
    // would otherwise leave one grid for each value it passed through.
    void prepare(const Scene& scene);
    // Builds the gradient field if it is not built yet.
    const GradientField& prepare_gradients();
    // Whether prepare(scene) would build nothing.
    bool prepared_for(const Scene& scene) const;

    // The gradient field, or null where no prepared scene needed it.
    const GradientField* gradients() const { return gradients_.get(); }
    // The bytes that the gradients hold (0 before they are prepared): a field of a few
    // members, which reads the volume's voxels, not a gradient per voxel.
    std::size_t gradient_bytes() const { return gradients_ ? gradients_->bytes() : 0; }
    // The min/max grid for `scene`, or null where it is not prepared.
    std::shared_ptr<const MinMaxGrid> min_max_grid(const Scene& scene) const;
    // The voxel pairs for frames of `scene`: null where they do not use them or they
    // are not prepared.
    const VoxelPairs* voxel_pairs(const Scene& scene) const;
    // The bytes that the voxel pairs hold (0 before they are prepared).
    std::size_t voxel_pair_bytes() const { return pairs_ ? pairs_->bytes() : 0; }

  private:
    std::shared_ptr<const Volume> volume_;
    std::shared_ptr<const GradientField> gradients_;
    // Per filter taps (corners, tri-cubic) and brick size (fine, coarse).
    std::array<std::shared_ptr<const MinMaxGrid>, 4> grids_;
    VoxelPairsPolicy pairs_policy_;
    std::shared_ptr<const VoxelPairs> pairs_;

    bool uses_voxel_pairs(const Scene& scene) const;
};

// Whether frames of the scene's mode read the volume's gradients.
bool mode_uses_gradients(const Scene& scene);

// Whether frames of `scene` read the cells of `volume` from its VoxelPairs: tri-linear
// MIP, where the pairs are possible and fit kLastLevelCacheBytes (see voxel_pairs.h).
bool mip_uses_voxel_pairs(const Scene& scene, const Volume& volume);

}  // namespace volvis
