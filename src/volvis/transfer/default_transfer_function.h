// Data-driven defaults: the first transfer functions and isovalue of a volume, taken from
// its histogram so that the object, not the background, its noise or the clutter around
// the object, is what shows.
//
// A scan is mostly background (air, or the liquid around a specimen) with one strong,
// narrow histogram peak, and the object's materials make further peaks above it. Across
// a blurred boundary between the background and the object the values that lie between
// theirs grow rarer where the value changes fastest, half way, so the histogram's lowest
// point between the two peaks is the boundary's value. Partial volumes, supports and
// containers of intermediate values fill the plateau below it; the object's densest
// part, and thin walls of dense containers, the sparse top of the histogram.
#pragma once

#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"
#include "volvis/volume/statistics.h"

namespace volvis {

struct HistogramPeaks {
    float background = 0.f;  // the centre of the background's peak
    float object = 0.f;      // the centre of the first object peak
    float valley = 0.f;      // the lowest point between the two: the boundary's value
    float top = 0.f;         // below it lie kObjectTopShare of the voxels above valley
    // False where no strong peak stands out above the background (a ramp, a distance
    // field): then `object` is the median of the voxels above the background's peak and
    // `valley` the midpoint.
    bool found_object_peak = false;
};

// The background is the most populated bin of the histogram (smoothed over 5 bins). The
// object peak is the first local maximum above it that rises kPeakProminence times above
// the lowest count between the two, which no ripple of a background's tail or a plateau
// of partial volumes does. Backgrounds are taken to be darker than the object, as in CT
// and most other scans.
inline constexpr double kPeakProminence = 2.0;
inline constexpr double kObjectTopShare = 0.99;
HistogramPeaks find_histogram_peaks(const Histogram1D& histogram);

struct DefaultTransferFunctions {
    TransferFunction1D transfer_function;
    float isovalue = 0.f;
    TransferFunction2D transfer_function_2d;
};

// From the peaks of the histogram (256 bins of the volume's): the isovalue at the valley;
// a 1D function transparent up to the valley, rising to a faint (0.1) warm colour at the
// object peak and to white of 0.6 at the top, transparent above, so that the object's
// outside reads as a translucent surface with its denser parts inside; one triangle
// widget on the valley, as wide at the largest gradient as the step from background to
// object (the background's noise, of small gradients and values near the background,
// lies outside it).
DefaultTransferFunctions default_transfer_functions(const Histogram1D& histogram);
DefaultTransferFunctions default_transfer_functions(const Volume& volume);

}  // namespace volvis
