#include "volvis/transfer/boundary_transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace volvis {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The colour of both functions at value v: warm at the range's minimum, white at its
// maximum, so that nested boundaries tell apart.
Rgb boundary_color(float v, ValueRange range) {
    const float span = range.max - range.min;
    const float t = span > 0.f ? std::clamp((v - range.min) / span, 0.f, 1.f) : 1.f;
    const Rgb warm{1.f, 0.55f, 0.25f};
    return {warm.r + t * (1.f - warm.r), warm.g + t * (1.f - warm.g),
            warm.b + t * (1.f - warm.b)};
}

}  // namespace

BoundaryAnalysis analyze_boundaries(const HistogramVolume& histogram, float max_opacity,
                                    float width) {
    const int n = histogram.value_bins();
    BoundaryAnalysis a;
    a.range = histogram.value_range();
    const std::size_t bins = std::size_t(n);
    std::vector<float> g(bins), h(bins);
    std::vector<bool> filled(bins);
    float g_max = 0.f, h_min = 0.f, h_max = 0.f;
    for (int i = 0; i < n; ++i) {
        a.value.push_back(histogram.values().center(i));
        filled[std::size_t(i)] = histogram.count(i) > 0;
        if (!filled[std::size_t(i)]) continue;
        g[std::size_t(i)] = histogram.mean_gradient(i);
        h[std::size_t(i)] = histogram.mean_second_derivative(i);
        g_max = std::max(g_max, g[std::size_t(i)]);
        h_min = std::min(h_min, h[std::size_t(i)]);
        h_max = std::max(h_max, h[std::size_t(i)]);
    }
    a.sigma =
        h_max > h_min ? 2.f * g_max / (std::sqrt(std::exp(1.f)) * (h_max - h_min)) : 1.f;
    const float half_width = width > 0.f ? width : a.sigma;
    const float threshold = kBoundaryGradientThreshold * g_max;
    for (int i = 0; i < n; ++i) {
        const float gi = g[std::size_t(i)] - threshold;
        const float p = filled[std::size_t(i)] && gi > 0.f
                            ? -a.sigma * a.sigma * h[std::size_t(i)] / gi
                            : kInfinity;
        a.distance.push_back(p);
        a.opacity.push_back(max_opacity * std::max(0.f, 1.f - std::abs(p) / half_width));
    }
    // A bin without voxels (a gap between the codes of integer data, or between the few
    // distances a small grid has) takes the opacity interpolated between the nearest
    // bins that have voxels, so that it does not split a boundary in two.
    for (int i = 0, previous = -1; i < n; ++i) {
        if (!filled[std::size_t(i)]) continue;
        if (previous >= 0)
            for (int j = previous + 1; j < i; ++j) {
                const float t = float(j - previous) / float(i - previous);
                a.opacity[std::size_t(j)] =
                    a.opacity[std::size_t(previous)] +
                    t * (a.opacity[std::size_t(i)] - a.opacity[std::size_t(previous)]);
            }
        previous = i;
    }
    // One boundary per run of opaque values, at its most opaque value; runs that never
    // reach half the largest opacity are the ripples of sparse bins.
    for (int i = 0; i < n;) {
        if (a.opacity[std::size_t(i)] <= 0.f) {
            ++i;
            continue;
        }
        int first = i, peak = i;
        for (; i < n && a.opacity[std::size_t(i)] > 0.f; ++i)
            if (a.opacity[std::size_t(i)] > a.opacity[std::size_t(peak)]) peak = i;
        if (a.opacity[std::size_t(peak)] < 0.5f * max_opacity) continue;
        a.boundaries.push_back(a.value[std::size_t(peak)]);
        a.boundary_extents.push_back(
            {histogram.values().lower(first), histogram.values().lower(i)});
    }
    return a;
}

BoundaryAnalysis analyze_boundaries(const Volume& volume) {
    return analyze_boundaries(HistogramVolume(volume));
}

TransferFunction1D boundary_transfer_function(const BoundaryAnalysis& a) {
    const int n = int(a.value.size());
    auto opacity = [&](int i) {
        return i >= 0 && i < n ? a.opacity[std::size_t(i)] : 0.f;
    };
    // A volume of a single value has no boundary, and its bins all one value.
    if (!(a.range.max > a.range.min))
        return TransferFunction1D(
            {{a.range.min, {}}, {std::nextafter(a.range.min, kInfinity), {}}});
    std::vector<ControlPoint> points;
    // The points where the opacity is not 0, the zeros around them, and the ends.
    for (int i = 0; i < n; ++i)
        if (i == 0 || i == n - 1 || opacity(i - 1) > 0.f || opacity(i) > 0.f ||
            opacity(i + 1) > 0.f) {
            const float v = a.value[std::size_t(i)];
            const Rgb c = boundary_color(v, a.range);
            points.push_back({v, {c.r, c.g, c.b, opacity(i)}});
        }
    return TransferFunction1D(std::move(points));
}

TransferFunction2D boundary_transfer_function_2d(const BoundaryAnalysis& a) {
    std::vector<TriangleWidget> widgets;
    const float bin = a.value.size() > 1 ? a.value[1] - a.value[0] : 1.f;
    for (std::size_t i = 0; i < a.boundaries.size(); ++i) {
        TriangleWidget w;
        w.base = a.boundaries[i];
        w.radius = std::max({a.boundaries[i] - a.boundary_extents[i].min,
                             a.boundary_extents[i].max - a.boundaries[i], bin});
        w.color = boundary_color(w.base, a.range);
        w.opacity = 0.5f;
        widgets.push_back(w);
    }
    return TransferFunction2D(std::move(widgets));
}

}  // namespace volvis
