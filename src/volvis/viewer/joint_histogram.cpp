#include "volvis/viewer/joint_histogram.h"

#include <algorithm>
#include <cmath>

namespace volvis::viewer {

JointHistogram::JointHistogram(const Volume& volume, const GradientField& gradients,
                               int value_bins, int gradient_bins)
    : values_(value_bins, volume.range()),
      gradients_(gradient_bins, ValueRange{0.f, gradients.max_magnitude()}),
      counts_(std::size_t(value_bins) * gradient_bins, 0) {
    Vec3i dims = volume.dims();
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) {
                int v = values_.bin_of(volume.value(x, y, z));
                int g = gradients_.bin_of(length(gradients.at(x, y, z)));
                if (v >= 0 && g >= 0) ++counts_[std::size_t(g) * value_bins + v];
            }
    max_count_ = *std::ranges::max_element(counts_);
}

float JointHistogram::log_density(int value_bin, int gradient_bin) const {
    if (max_count_ == 0) return 0.f;
    return float(std::log1p(double(count(value_bin, gradient_bin))) /
                 std::log1p(double(max_count_)));
}

}  // namespace volvis::viewer
