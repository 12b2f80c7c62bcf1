// VolumeData: a volume together with what is derived from it once and reused by every
// frame (gradients, their largest magnitude, the min/max grids), built lazily and
// thread-safely on first use.
#pragma once

#include <memory>
#include <mutex>

#include "volvis/render/min_max_grid.h"
#include "volvis/sample/gradient_field.h"
#include "volvis/volume/volume.h"

namespace volvis {

struct BrickClassification;  // the renderer's per-mode view of the bricks (renderer.cpp)

class VolumeData {
  public:
    explicit VolumeData(std::shared_ptr<const Volume> volume)
        : volume_(std::move(volume)) {}
    explicit VolumeData(Volume volume)
        : volume_(std::make_shared<const Volume>(std::move(volume))) {}

    const Volume& volume() const { return *volume_; }
    std::shared_ptr<const Volume> shared_volume() const { return volume_; }
    const GradientField& gradients() const {
        std::call_once(gradients_once_, [this] { gradients_ = GradientField(*volume_); });
        return gradients_;
    }
    // The min/max grid for filters that read `taps` (tri-cubic ones with the Keys
    // parameter `cubic_a`), with bricks of `brick_size` (MinMaxGrid::kFineBrick or
    // kCoarseBrick) cells. Per brick size the tri-cubic grid is kept for the parameter
    // last asked for: a viewer's slider would otherwise leave one grid for each value it
    // passed through.
    std::shared_ptr<const MinMaxGrid> min_max_grid(FilterTaps taps, int brick_size,
                                                   float cubic_a) const {
        const std::size_t i =
            2 * std::size_t(taps) + (brick_size == MinMaxGrid::kCoarseBrick ? 1 : 0);
        std::lock_guard<std::mutex> lock(min_max_mutex_);
        std::shared_ptr<const MinMaxGrid>& grid = min_max_[i];
        if (!grid || (taps == FilterTaps::Cubic && grid->cubic_a() != cubic_a))
            grid =
                std::make_shared<const MinMaxGrid>(*volume_, taps, brick_size, cubic_a);
        return grid;
    }

    // The renderer keeps the classification of its last frame here: the next frame takes
    // it over if it would classify the bricks alike.
    std::shared_ptr<const BrickClassification> kept_classification() const {
        std::lock_guard<std::mutex> lock(classification_mutex_);
        return classification_;
    }
    void keep_classification(std::shared_ptr<const BrickClassification> c) const {
        std::lock_guard<std::mutex> lock(classification_mutex_);
        classification_ = std::move(c);
    }

  private:
    std::shared_ptr<const Volume> volume_;
    mutable std::once_flag gradients_once_;
    mutable GradientField gradients_;
    mutable std::mutex min_max_mutex_;
    mutable std::shared_ptr<const MinMaxGrid> min_max_[4];
    mutable std::mutex classification_mutex_;
    mutable std::shared_ptr<const BrickClassification> classification_;
};

}  // namespace volvis
