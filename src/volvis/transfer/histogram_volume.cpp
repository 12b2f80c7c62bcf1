#include "volvis/transfer/histogram_volume.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "volvis/util/error.h"
#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

// The volume as floats, filtered by (1 4 6 4 1)/16 along each axis in turn, the border
// voxels repeated beyond the edges.
std::vector<float> smoothed_voxels(const Volume& volume) {
    const Vec3i d = volume.dims();
    std::vector<float> field(volume.voxel_count());
    visit_voxel_type(volume.type(), [&](auto t) {
        using T = decltype(t);
        const T* v = volume.data<T>();
        for (std::size_t i = 0; i < field.size(); ++i) field[i] = float(v[i]);
    });
    const int n[3] = {d.x, d.y, d.z};
    const std::size_t stride[3] = {1, std::size_t(d.x), std::size_t(d.x) * d.y};
    constexpr float kWeights[5] = {1.f / 16, 4.f / 16, 6.f / 16, 4.f / 16, 1.f / 16};
    for (int axis = 0; axis < 3; ++axis) {
        const int length = n[axis];
        // Every line along `axis`: its first voxel runs over the other two axes, the
        // slabs of the outer one on all cores.
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        parallel_ranges(n[b], [&](int j0, int j1) {
            std::vector<float> line(static_cast<std::size_t>(length));
            for (int j = j0; j < j1; ++j)
                for (int i = 0; i < n[a]; ++i) {
                    float* start = field.data() + std::size_t(i) * stride[a] +
                                   std::size_t(j) * stride[b];
                    for (int k = 0; k < length; ++k)
                        line[std::size_t(k)] = start[k * stride[axis]];
                    for (int k = 0; k < length; ++k) {
                        float sum = 0.f;
                        for (int o = -2; o <= 2; ++o)
                            sum += kWeights[o + 2] *
                                   line[std::size_t(std::clamp(k + o, 0, length - 1))];
                        start[k * stride[axis]] = sum;
                    }
                }
        });
    }
    return field;
}

// Calls f(value, gradient magnitude, second directional derivative) for every voxel off
// the border of the smoothed field s whose z lies in [z0, z1), from central
// differences: the gradient g and the Hessian H give the derivative along g as
// g^T H g / |g|^2.
template <typename F>
void for_each_derivative(const std::vector<float>& s, Vec3i d, int z0, int z1, F&& f) {
    const std::ptrdiff_t sx = 1, sy = d.x, sz = std::ptrdiff_t(d.x) * d.y;
    for (int z = std::max(z0, 1); z < std::min(z1, d.z - 1); ++z)
        for (int y = 1; y < d.y - 1; ++y)
            for (int x = 1; x < d.x - 1; ++x) {
                const float* c = s.data() + x * sx + y * sy + z * sz;
                auto at = [c](std::ptrdiff_t offset) { return c[offset]; };
                const float gx = 0.5f * (at(sx) - at(-sx)),
                            gy = 0.5f * (at(sy) - at(-sy)),
                            gz = 0.5f * (at(sz) - at(-sz));
                const float hxx = at(sx) - 2.f * c[0] + at(-sx),
                            hyy = at(sy) - 2.f * c[0] + at(-sy),
                            hzz = at(sz) - 2.f * c[0] + at(-sz);
                auto cross = [&](std::ptrdiff_t u, std::ptrdiff_t v) {
                    return 0.25f * (at(u + v) - at(u - v) - at(-u + v) + at(-u - v));
                };
                const float hxy = cross(sx, sy), hxz = cross(sx, sz), hyz = cross(sy, sz);
                const float g2 = gx * gx + gy * gy + gz * gz;
                float h = 0.f;
                if (g2 > 0.f)
                    h = (gx * gx * hxx + gy * gy * hyy + gz * gz * hzz +
                         2.f * (gx * gy * hxy + gx * gz * hxz + gy * gz * hyz)) /
                        g2;
                f(c[0], std::sqrt(g2), h);
            }
}

}  // namespace

HistogramVolume::HistogramVolume(const Volume& volume, int value_bins, int gradient_bins,
                                 int second_derivative_bins)
    : values_(value_bins, volume.range()),
      gradients_(gradient_bins, {0.f, 0.f}),
      second_derivatives_(second_derivative_bins, {0.f, 0.f}) {
    const Vec3i d = volume.dims();
    if (second_derivative_bins % 2 == 0)
        throw Error(str_cat("histogram volume: ", second_derivative_bins,
                            " second-derivative bins, need an odd count"));
    const std::vector<float> field = smoothed_voxels(volume);
    // Two passes over slabs of z planes on all cores: the largest derivatives, for the
    // bins, then the counts.
    float max_gradient = 0.f, max_second = 0.f;
    std::mutex merge;
    parallel_ranges(d.z, [&](int z0, int z1) {
        float g_max = 0.f, h_max = 0.f;
        for_each_derivative(field, d, z0, z1, [&](float, float g, float h) {
            g_max = std::max(g_max, g);
            h_max = std::max(h_max, std::abs(h));
        });
        std::lock_guard lock(merge);
        max_gradient = std::max(max_gradient, g_max);
        max_second = std::max(max_second, h_max);
    });
    gradients_ = Histogram1D(gradient_bins, {0.f, max_gradient});
    second_derivatives_ = Histogram1D(second_derivative_bins, {-max_second, max_second});
    counts_.assign(std::size_t(value_bins) * gradient_bins * second_derivative_bins, 0);
    parallel_ranges(d.z, [&](int z0, int z1) {
        for_each_derivative(field, d, z0, z1, [&](float value, float g, float h) {
            const int v = values_.bin_of(value);
            if (v < 0) return;
            std::atomic_ref<std::uint64_t>(
                counts_[index(v, gradients_.bin_of(g), second_derivatives_.bin_of(h))])
                .fetch_add(1, std::memory_order_relaxed);
        });
    });
}

std::uint64_t HistogramVolume::count(int value_bin, int gradient_bin,
                                     int second_derivative_bin) const {
    return counts_[index(value_bin, gradient_bin, second_derivative_bin)];
}

std::uint64_t HistogramVolume::count(int value_bin) const {
    std::uint64_t total = 0;
    for (int g = 0; g < gradient_bins(); ++g)
        for (int h = 0; h < second_derivative_bins(); ++h)
            total += count(value_bin, g, h);
    return total;
}

float HistogramVolume::mean_gradient(int value_bin) const {
    double sum = 0.0;
    std::uint64_t total = 0;
    for (int g = 0; g < gradient_bins(); ++g)
        for (int h = 0; h < second_derivative_bins(); ++h) {
            const std::uint64_t c = count(value_bin, g, h);
            sum += double(c) * gradients_.center(g);
            total += c;
        }
    return total > 0 ? float(sum / double(total)) : 0.f;
}

float HistogramVolume::mean_second_derivative(int value_bin) const {
    double sum = 0.0;
    std::uint64_t total = 0;
    for (int g = 0; g < gradient_bins(); ++g)
        for (int h = 0; h < second_derivative_bins(); ++h) {
            const std::uint64_t c = count(value_bin, g, h);
            sum += double(c) * second_derivatives_.center(h);
            total += c;
        }
    return total > 0 ? float(sum / double(total)) : 0.f;
}

}  // namespace volvis
