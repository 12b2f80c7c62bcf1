#include "volvis/transfer/preintegration.h"

#include <algorithm>
#include <cmath>

namespace volvis {

namespace {

// An opacity of 1 per step is an infinite extinction; this one leaves 1e-6 of the light
// through a reference step, which is opaque at 8 bits.
constexpr float kMaxExtinction = 13.8155f;  // -ln(1e-6)

float extinction(float alpha) {
    return alpha >= 1.f ? kMaxExtinction : std::min(-std::log1p(-alpha), kMaxExtinction);
}

}  // namespace

// With the extinction tau(s) = -ln(1 - a(s)) per reference step, a segment of length d
// whose value runs linearly from sf to sb has opacity 1 - exp(-d mean(tau)), the mean
// over [sf, sb] being (T(sb) - T(sf)) / (sb - sf) for the integral function T of tau
// (the trick that makes the table O(n^2) and not O(n^3)). Its colour is the mean of the
// colours weighted by tau, (K(sb) - K(sf)) / (T(sb) - T(sf)) with K the integral of
// tau c: exact for a constant colour, and the plain sample's colour as sb -> sf.
PreintegrationTable::PreintegrationTable(const TransferFunction1D& tf, float lo, float hi,
                                         float step)
    : lo_(lo),
      scale_(hi > lo ? float(kSize - 1) / (hi - lo) : 0.f),
      entries_(std::size_t(kSize) * kSize) {
    constexpr int kFine = (kSize - 1) * kOversampling + 1;
    // The integrals in double: T grows over the whole domain, and its differences
    // between neighbouring entries must keep their digits.
    std::vector<double> tau_integral(kFine), color_integral(std::size_t(kFine) * 3);
    std::vector<Rgba> at(kFine);
    for (int i = 0; i < kFine; ++i)
        at[std::size_t(i)] = tf.evaluate(std::lerp(lo, hi, float(i) / float(kFine - 1)));
    // In units of one table entry: the trapezoid rule over the fine evaluations.
    const double h = 1.0 / kOversampling;
    double t = 0.0, k[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < kFine; ++i) {
        if (i > 0) {
            const Rgba &a = at[std::size_t(i) - 1], &b = at[std::size_t(i)];
            const double ta = extinction(a.a), tb = extinction(b.a);
            t += 0.5 * h * (ta + tb);
            k[0] += 0.5 * h * (ta * a.r + tb * b.r);
            k[1] += 0.5 * h * (ta * a.g + tb * b.g);
            k[2] += 0.5 * h * (ta * a.b + tb * b.b);
        }
        tau_integral[std::size_t(i)] = t;
        for (int c = 0; c < 3; ++c) color_integral[std::size_t(i) * 3 + c] = k[c];
    }
    for (int front = 0; front < kSize; ++front)
        for (int back = 0; back < kSize; ++back) {
            const std::size_t f = std::size_t(front) * kOversampling,
                              b = std::size_t(back) * kOversampling;
            Rgba& e = entries_[std::size_t(front) * kSize + std::size_t(back)];
            const double dt = tau_integral[b] - tau_integral[f];
            if (front == back || std::abs(dt) < 1e-12) {
                // A constant value, or a segment through transparent values only.
                const Rgba& c = at[(f + b) / 2];
                e = {c.r, c.g, c.b,
                     c.a >= 1.f ? 1.f : 1.f - std::exp(-step * extinction(c.a))};
                continue;
            }
            auto mean_color = [&](int c) {
                return float((color_integral[b * 3 + std::size_t(c)] -
                              color_integral[f * 3 + std::size_t(c)]) /
                             dt);
            };
            const double mean_tau = dt / double(back - front);
            // Opaque all along: opaque at any step, as a sample of opacity 1 is.
            const bool opaque = mean_tau >= kMaxExtinction * (1.0 - 1e-6);
            e = {std::clamp(mean_color(0), 0.f, 1.f), std::clamp(mean_color(1), 0.f, 1.f),
                 std::clamp(mean_color(2), 0.f, 1.f),
                 opaque ? 1.f : float(1.0 - std::exp(-double(step) * mean_tau))};
        }
}

}  // namespace volvis
