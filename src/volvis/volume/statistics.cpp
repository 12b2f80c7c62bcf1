#include "volvis/volume/statistics.h"

#include <algorithm>
#include <cmath>

#include "volvis/util/error.h"

namespace volvis {

namespace {

// Calls f(value) for every voxel of `volume`, as float.
template <typename F>
void for_each_value(const Volume& volume, F&& f) {
    visit_voxel_type(volume.type(), [&](auto t) {
        using T = decltype(t);
        const T* v = volume.data<T>();
        for (std::size_t i = 0, n = volume.voxel_count(); i < n; ++i) f(float(v[i]));
    });
}

}  // namespace

double mean_value(const Volume& volume) {
    double sum = 0.0;
    std::uint64_t count = 0;
    for_each_value(volume, [&](float value) {
        if (std::isnan(value)) return;
        sum += value;
        ++count;
    });
    return count > 0 ? sum / double(count) : 0.0;
}

Histogram1D::Histogram1D(int bin_count, ValueRange range) : range_(range) {
    if (bin_count < 1)
        throw Error(str_cat("histogram: ", bin_count, " bins, need at least 1"));
    if (!std::isfinite(range.min) || !std::isfinite(range.max) || range.min > range.max)
        throw Error(str_cat("histogram: range ", range.min, " .. ", range.max,
                            " must be finite and ordered"));
    counts_.assign(std::size_t(bin_count), 0);
}

Histogram1D Histogram1D::of(const Volume& volume, int bin_count) {
    Histogram1D histogram(bin_count, volume.range());
    histogram.add(volume);
    return histogram;
}

void Histogram1D::add(float value) {
    int bin = bin_of(value);
    if (bin < 0) return;
    ++counts_[std::size_t(bin)];
    ++total_;
}

void Histogram1D::add(const Volume& volume) {
    for_each_value(volume, [&](float value) { add(value); });
}

std::uint64_t Histogram1D::max_count() const {
    return *std::max_element(counts_.begin(), counts_.end());
}

int Histogram1D::bin_of(float value) const {
    if (!(value >= range_.min && value <= range_.max)) return -1;  // also NaN
    double width = double(range_.max) - range_.min;
    if (width <= 0.0) return 0;
    int bin = int((double(value) - range_.min) / width * bin_count());
    return std::min(bin, bin_count() - 1);
}

float Histogram1D::lower(int bin) const {
    double width = double(range_.max) - range_.min;
    return float(range_.min + width * bin / bin_count());
}

float Histogram1D::center(int bin) const {
    double width = double(range_.max) - range_.min;
    return float(range_.min + width * (bin + 0.5) / bin_count());
}

}  // namespace volvis
