#include "volvis/transfer/default_transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace volvis {

namespace {

constexpr int kDefaultBins = 256;
constexpr int kSmoothingRadius = 2;  // bins on either side

// The counts averaged over 2 kSmoothingRadius + 1 bins, so that single-bin ripples (a
// 16-bit volume's empty bins between used codes, noise in sparse bins) are no peaks.
std::vector<double> smoothed_counts(const Histogram1D& histogram) {
    const int n = histogram.bin_count();
    std::vector<double> smoothed(std::size_t(n), 0.0);
    for (int i = 0; i < n; ++i) {
        int lo = std::max(0, i - kSmoothingRadius),
            hi = std::min(n - 1, i + kSmoothingRadius);
        double sum = 0.0;
        for (int j = lo; j <= hi; ++j) sum += double(histogram.count(j));
        smoothed[std::size_t(i)] = sum / double(hi - lo + 1);
    }
    return smoothed;
}

// The bin of the highest raw count within kSmoothingRadius of `bin`: a peak of the
// smoothed counts lies off the raw peak where the peak is lopsided.
int raw_peak_near(const Histogram1D& histogram, int bin) {
    int best = bin;
    for (int j = std::max(0, bin - kSmoothingRadius);
         j <= std::min(histogram.bin_count() - 1, bin + kSmoothingRadius); ++j)
        if (histogram.count(j) > histogram.count(best)) best = j;
    return best;
}

}  // namespace

HistogramPeaks find_histogram_peaks(const Histogram1D& histogram) {
    const std::vector<double> counts = smoothed_counts(histogram);
    const int n = int(counts.size());
    const int background =
        int(std::max_element(counts.begin(), counts.end()) - counts.begin());
    HistogramPeaks peaks;
    peaks.background = histogram.center(raw_peak_near(histogram, background));

    int valley = background, object = -1;
    for (int i = background + 1; i < n && object < 0; ++i) {
        const double c = counts[std::size_t(i)];
        if (c <= counts[std::size_t(valley)]) valley = i;  // the last of equal lows
        const bool local_maximum = c > counts[std::size_t(i - 1)] &&
                                   (i + 1 == n || c >= counts[std::size_t(i + 1)]);
        if (local_maximum && c >= kPeakProminence * counts[std::size_t(valley)] &&
            c > 0.0)
            object = i;
    }
    peaks.found_object_peak = object >= 0;
    // Voxels above the valley (above the background where there is no peak), and the
    // bin where a given share of them is reached.
    const int first =
        std::min(peaks.found_object_peak ? valley + 1 : background + 1, n - 1);
    std::uint64_t above = 0;
    for (int i = first; i < n; ++i) above += histogram.count(i);
    auto quantile = [&](double share) {
        std::uint64_t seen = 0;
        for (int i = first; i < n; ++i) {
            seen += histogram.count(i);
            if (double(seen) >= share * double(above)) return i;
        }
        return n - 1;
    };
    if (peaks.found_object_peak) {
        peaks.object = histogram.center(raw_peak_near(histogram, object));
        peaks.valley = histogram.center(valley);
    } else {
        peaks.object = histogram.center(quantile(0.5));
        peaks.valley = 0.5f * (peaks.background + peaks.object);
    }
    peaks.top = std::max(histogram.center(quantile(kObjectTopShare)), peaks.object);
    return peaks;
}

DefaultTransferFunctions default_transfer_functions(const Histogram1D& histogram) {
    const ValueRange range = histogram.range();
    const HistogramPeaks peaks = find_histogram_peaks(histogram);
    const float span = std::max(range.max - range.min, 1e-6f);
    DefaultTransferFunctions defaults;
    defaults.isovalue = peaks.valley;

    // Control points must be distinct: one bin apart at least (where bins are narrower
    // than floats, the next float).
    const float bin = span / float(histogram.bin_count());
    const Rgba clear{0.f, 0.f, 0.f, 0.f}, warm{1.f, 0.8f, 0.6f, 0.1f},
        white{1.f, 1.f, 1.f, 0.6f};
    std::vector<ControlPoint> points{{range.min, clear}};
    auto add = [&](float value, Rgba color) {
        const float previous = points.back().value;
        points.push_back(
            {std::max({value, previous + bin,
                       std::nextafter(previous, std::numeric_limits<float>::infinity())}),
             color});
    };
    add(peaks.valley, clear);
    add(peaks.object, warm);
    add(peaks.top, white);
    add(peaks.top + bin, clear);
    if (points.back().value < range.max) add(range.max, clear);
    defaults.transfer_function = TransferFunction1D(std::move(points));

    TriangleWidget widget;
    widget.base = peaks.valley;
    widget.radius = std::max(peaks.object - peaks.background, bin);
    widget.color = {1.f, 0.8f, 0.6f};
    widget.opacity = 0.5f;
    defaults.transfer_function_2d = TransferFunction2D({widget});
    return defaults;
}

DefaultTransferFunctions default_transfer_functions(const Volume& volume) {
    return default_transfer_functions(Histogram1D::of(volume, kDefaultBins));
}

}  // namespace volvis
