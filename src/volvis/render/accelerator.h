// Accelerator: what is derived from a volume once and reused by every frame of it (the
// gradient field, its largest magnitude, and the min/max grids of empty-space
// skipping). It is a value the caller owns: prepare() builds what a scene needs, and
// render() only reads it.
#pragma once

#include <array>
#include <memory>

#include "volvis/render/min_max_grid.h"
#include "volvis/sample/gradient_field.h"
#include "volvis/scene/scene.h"
#include "volvis/volume/volume.h"

namespace volvis {

class Accelerator {
  public:
    explicit Accelerator(std::shared_ptr<const Volume> volume);

    const Volume& volume() const { return *volume_; }
    const std::shared_ptr<const Volume>& shared_volume() const { return volume_; }

    // Builds what frames of `scene` need that is not built yet: the gradient field for
    // the modes that shade or classify by gradient magnitude, the min/max grid of the
    // scene's filter and brick size. A tri-cubic grid is kept for the Keys parameter
    // last prepared for: a viewer's slider would otherwise leave one grid for each value
    // it passed through.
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

  private:
    std::shared_ptr<const Volume> volume_;
    std::shared_ptr<const GradientField> gradients_;
    // Per filter taps (corners, tri-cubic) and brick size (fine, coarse).
    std::array<std::shared_ptr<const MinMaxGrid>, 4> grids_;
};

// Whether frames of the scene's mode read the volume's gradients.
bool mode_uses_gradients(const Scene& scene);

}  // namespace volvis
