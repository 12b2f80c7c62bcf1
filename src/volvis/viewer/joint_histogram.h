// JointHistogram: voxel counts over data value x gradient magnitude, the backdrop of the 2D
// transfer-function editor. Both axes are binned as Histogram1D bins them.
#pragma once

#include <cstdint>
#include <vector>

#include "volvis/sample/gradient_field.h"
#include "volvis/volume/statistics.h"
#include "volvis/volume/volume.h"

namespace volvis::viewer {

class JointHistogram {
  public:
    // Values over the volume's range, gradient magnitudes over [0, largest]. Throws Error
    // unless both bin counts are >= 1.
    JointHistogram(const Volume& volume, const GradientField& gradients, int value_bins,
                   int gradient_bins);

    int value_bins() const { return values_.bin_count(); }
    int gradient_bins() const { return gradients_.bin_count(); }
    ValueRange value_range() const { return values_.range(); }
    float max_gradient() const { return gradients_.range().max; }

    std::uint64_t count(int value_bin, int gradient_bin) const {
        return counts_[std::size_t(gradient_bin) * value_bins() + value_bin];
    }
    // log(1 + count) / log(1 + largest count), in [0, 1]: what the editor shows, as a few
    // bins otherwise hold nearly every voxel.
    float log_density(int value_bin, int gradient_bin) const;

  private:
    Histogram1D values_, gradients_;  // the binning of each axis (their counts unused)
    std::vector<std::uint64_t> counts_;
    std::uint64_t max_count_ = 0;
};

}  // namespace volvis::viewer
