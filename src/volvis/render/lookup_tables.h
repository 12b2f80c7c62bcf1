// Transfer functions sampled into tables once per frame, with opacity corrected for the
// sampling step: a' = 1 - (1 - a)^(step / reference step).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "volvis/transfer/preintegration.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"
#include "volvis/util/simd.h"
#include "volvis/volume/volume.h"

namespace volvis {

// The entry nearest to table position `position`, clamped to the table. NaN (a sample of
// NaN voxels) takes entry 0, like values below the range, which every preset makes
// transparent; the comparisons keep the conversion to int defined for NaN and infinities.
inline int nearest_entry(float position, int size) {
    float f = position + 0.5f;
    if (!(f > 0.f)) return 0;
    return f >= float(size - 1) ? size - 1 : int(f);
}

// The first and last entries of a table of `size` entries, entry i at value lo + i / scale
// (nearest entry), that the values in `r` map to. Safe for infinite ranges, which is what
// a brick holding a NaN has.
struct EntrySpan {
    int first, last;
};
inline EntrySpan entry_span(float lo, float scale, int size, ValueRange r) {
    auto entry = [&](float v) {
        float f = (v - lo) * scale + 0.5f;
        if (!(f > 0.f)) return 0;
        return f >= float(size - 1) ? size - 1 : int(f);
    };
    if (scale == 0.f) return {0, 0};
    return {entry(r.min), entry(r.max)};
}

// Opacity `alpha`, defined for a step of 1, corrected for a step of `step`.
inline float correct_opacity(float alpha, float step) {
    if (alpha >= 1.f) return 1.f;
    if (alpha == 0.f) return 0.f;  // what pow gives, without the call
    // pow(b, 1) is b for every b in [0, 1] (glibc's powf, checked for each float), so
    // the frames at the reference step skip the call.
    return 1.f - (step == 1.f ? 1.f - alpha : std::pow(1.f - alpha, step));
}

class LookupTable1D {
  public:
    static constexpr int kSize = 4096;

    LookupTable1D() = default;
    // With `preintegrate`, also the table of segments between samples (segments()).
    LookupTable1D(const TransferFunction1D& tf, float lo, float hi, float step,
                  bool preintegrate = false)
        : lo_(lo),
          scale_(hi > lo ? float(kSize - 1) / (hi - lo) : 0.f),
          entries_(tf.lookup_table(lo, hi, kSize)),
          corrected_(entries_) {
        for (Rgba& c : corrected_) c.a = correct_opacity(c.a, step);
        if (preintegrate) segments_ = PreintegrationTable(tf, lo, hi, step);
    }

    int index(float value) const { return nearest_entry((value - lo_) * scale_, kSize); }
    // index() on each lane: clamping before the conversion keeps it defined for NaN and
    // the infinities, which take the first and last entry as in nearest_entry().
    simd::Int index(simd::Float value) const {
        simd::Float f = (value - lo_) * scale_ + 0.5f;
        f = simd::min(simd::max(f, simd::splat(0.f)), simd::splat(float(kSize - 1)));
        return simd::to_int(f);
    }
    EntrySpan entries(ValueRange r) const { return entry_span(lo_, scale_, kSize, r); }
    // The colour with opacity per reference step, for code that modulates opacity before
    // correcting it.
    const Rgba& entry(int i) const { return entries_[i]; }
    float corrected_alpha(int i) const { return corrected_[i].a; }
    // The entries i with corrected opacity: red, green, blue and opacity in channel[0]
    // to channel[3].
    void corrected_entries(simd::Int i, simd::Float channel[4]) const {
        static_assert(sizeof(Rgba) == 4 * sizeof(float));
        simd::load_lane_quads(&corrected_.data()->r, i * 4, channel);
    }

    // Whether segments() holds the pre-integrated segments between samples.
    bool preintegrated() const { return !segments_.empty(); }
    // The pre-integrated segments between samples, with opacity for the step.
    const PreintegrationTable& segments() const { return segments_; }

  private:
    float lo_ = 0.f, scale_ = 0.f;
    std::vector<Rgba> entries_;
    std::vector<Rgba> corrected_;  // the entries with opacity corrected for the step
    PreintegrationTable segments_;
};

// The 2D transfer function over [lo, hi] x [0, max_gradient], nearest-entry lookup.
class LookupTable2D {
  public:
    static constexpr int kValues = 512, kGradients = 256;

    LookupTable2D() = default;
    LookupTable2D(const TransferFunction2D& tf, float lo, float hi, float max_gradient)
        : lo_(lo),
          value_scale_(hi > lo ? float(kValues - 1) / (hi - lo) : 0.f),
          gradient_scale_(max_gradient > 0.f ? float(kGradients - 1) / max_gradient
                                             : 0.f),
          entries_(std::size_t(kValues) * kGradients) {
        for (int j = 0; j < kGradients; ++j)
            for (int i = 0; i < kValues; ++i) {
                float v = lo + (hi - lo) * float(i) / float(kValues - 1);
                float g = max_gradient * float(j) / float(kGradients - 1);
                entries_[std::size_t(j) * kValues + i] = tf.evaluate(v, g, max_gradient);
            }
    }

    const Rgba& lookup(float value, float gradient_magnitude) const {
        int i = nearest_entry((value - lo_) * value_scale_, kValues);
        int j = nearest_entry(gradient_magnitude * gradient_scale_, kGradients);
        return entry(i, j);
    }
    // Entry i of the value axis and j of the gradient axis.
    const Rgba& entry(int i, int j) const {
        return entries_[std::size_t(j) * kValues + i];
    }
    // The value entries that the values in r map to.
    EntrySpan value_entries(ValueRange r) const {
        return entry_span(lo_, value_scale_, kValues, r);
    }

  private:
    float lo_ = 0.f, value_scale_ = 0.f, gradient_scale_ = 0.f;
    std::vector<Rgba> entries_;
};

}  // namespace volvis
