// The histogram volume of Kindlmann and Durkin ("Semi-Automatic Generation of Transfer
// Functions for Direct Volume Rendering", VolVis 1998): voxel counts over data value x
// gradient magnitude x second directional derivative along the gradient, and from it, per
// value, the mean gradient magnitude g(v) and mean second derivative h(v) that locate
// the boundaries between materials.
//
// The derivatives are measured on the volume smoothed by a binomial filter (1 4 6 4 1)/16
// on each axis (a Gaussian of about one voxel's standard deviation), in data units per
// voxel: the method assumes boundaries that are blurred steps, which sampled phantoms
// with sharp edges are not, and second differences of raw voxels are mostly noise. The
// smoothed copy takes 4 bytes a voxel while the histogram volume is made.
#pragma once

#include <cstdint>
#include <vector>

#include "volvis/volume/statistics.h"
#include "volvis/volume/volume.h"

namespace volvis {

class HistogramVolume {
  public:
    // Bins: values over the volume's range; gradient magnitudes over [0, largest];
    // second derivatives over [-largest |h|, +largest |h|] with an odd bin count, so that
    // one bin is centred on 0. The voxels of the one-voxel border, whose differences are
    // not central, are not counted (so nothing is in a volume under 3 voxels on an
    // axis). Throws Error unless every bin count is >= 1 and the second derivative's is
    // odd.
    HistogramVolume(const Volume& volume, int value_bins = 256, int gradient_bins = 64,
                    int second_derivative_bins = 65);

    int value_bins() const { return values_.bin_count(); }
    int gradient_bins() const { return gradients_.bin_count(); }
    int second_derivative_bins() const { return second_derivatives_.bin_count(); }
    ValueRange value_range() const { return values_.range(); }
    // The binning of each axis (their counts are unused).
    const Histogram1D& values() const { return values_; }
    const Histogram1D& gradients() const { return gradients_; }
    const Histogram1D& second_derivatives() const { return second_derivatives_; }

    std::uint64_t count(int value_bin, int gradient_bin, int second_derivative_bin) const;
    // Voxels in a value bin, over all gradients and second derivatives.
    std::uint64_t count(int value_bin) const;

    // The means over the voxels of value bin v of the gradient magnitude and the second
    // derivative, from the bin centres; 0 where the bin is empty.
    float mean_gradient(int value_bin) const;
    float mean_second_derivative(int value_bin) const;

  private:
    std::size_t index(int v, int g, int h) const {
        return (std::size_t(v) * gradient_bins() + std::size_t(g)) *
                   second_derivative_bins() +
               std::size_t(h);
    }

    Histogram1D values_, gradients_, second_derivatives_;
    std::vector<std::uint64_t> counts_;
};

}  // namespace volvis
