#include "volvis/sample/gradient_field.h"

#include <algorithm>
#include <thread>

namespace volvis {

namespace {

template <typename T>
void compute_gradients(const Volume& volume, std::vector<Vec3f>& out, int z_begin,
                       int z_end) {
    const T* v = volume.data<T>();
    Vec3i d = volume.dims();
    Vec3f inv_spacing = Vec3f(1.f, 1.f, 1.f) / volume.spacing();
    std::ptrdiff_t sy = d.x, sz = std::ptrdiff_t(d.x) * d.y;
    // Difference quotient along one axis: central inside, one-sided at the border.
    auto diff = [&](std::ptrdiff_t at, int i, int n, std::ptrdiff_t stride) {
        int lo = std::max(i - 1, 0), hi = std::min(i + 1, n - 1);
        if (hi == lo) return 0.f;
        return (float(v[at + (hi - i) * stride]) - float(v[at - (i - lo) * stride])) /
               float(hi - lo);
    };
    for (int z = z_begin; z < z_end; ++z)
        for (int y = 0; y < d.y; ++y)
            for (int x = 0; x < d.x; ++x) {
                std::ptrdiff_t at = x + sy * y + sz * z;
                out[at] = Vec3f(diff(at, x, d.x, 1), diff(at, y, d.y, sy),
                                diff(at, z, d.z, sz)) *
                          inv_spacing;
            }
}

}  // namespace

GradientField::GradientField(const Volume& volume)
    : dims_(volume.dims()), gradients_(volume.voxel_count()) {
    // Slabs of z planes on all cores: this runs once per volume but on large volumes it
    // is the longest part of loading.
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> workers;
    for (unsigned t = 0; t < threads; ++t) {
        int z0 = int(std::int64_t(dims_.z) * t / threads);
        int z1 = int(std::int64_t(dims_.z) * (t + 1) / threads);
        workers.emplace_back([&, z0, z1] {
            visit_voxel_type(volume.type(), [&](auto tag) {
                compute_gradients<decltype(tag)>(volume, gradients_, z0, z1);
            });
        });
    }
    for (std::thread& w : workers) w.join();
    float max_squared = 0.f;
    for (const Vec3f& g : gradients_) max_squared = std::max(max_squared, dot(g, g));
    max_magnitude_ = std::sqrt(max_squared);
}

Vec3f GradientField::interpolate(Vec3f p) const {
    int cell[3];
    float f[3];
    std::ptrdiff_t step[3];
    const std::ptrdiff_t stride[3] = {1, dims_.x, std::ptrdiff_t(dims_.x) * dims_.y};
    for (int a = 0; a < 3; ++a) {
        float clamped = std::clamp(p[a], 0.f, float(dims_[a] - 1));
        cell[a] = std::min(int(clamped), std::max(dims_[a] - 2, 0));
        f[a] = clamped - float(cell[a]);
        step[a] = dims_[a] > 1 ? stride[a] : 0;
    }
    const Vec3f* c =
        gradients_.data() + cell[0] + stride[1] * cell[1] + stride[2] * cell[2];
    auto lerp = [](Vec3f a, Vec3f b, float t) { return a + (b - a) * t; };
    Vec3f c00 = lerp(c[0], c[step[0]], f[0]);
    Vec3f c10 = lerp(c[step[1]], c[step[1] + step[0]], f[0]);
    Vec3f c01 = lerp(c[step[2]], c[step[2] + step[0]], f[0]);
    Vec3f c11 = lerp(c[step[2] + step[1]], c[step[2] + step[1] + step[0]], f[0]);
    return lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2]);
}

simd::Vec3 GradientField::interpolate(simd::Float x, simd::Float y, simd::Float z) const {
    using namespace simd;
    const std::int32_t stride[3] = {1, dims_.x, dims_.x * dims_.y};
    Int cell[3];
    Float f[3];
    std::int32_t step[3];
    const Float p[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
        Float clamped = min(max(p[a], splat(0.f)), splat(float(dims_[a] - 1)));
        cell[a] = min(to_int(clamped), splat(std::max(dims_[a] - 2, 0)));
        f[a] = clamped - to_float(cell[a]);
        step[a] = dims_[a] > 1 ? stride[a] : 0;
    }
    // Offsets in floats: three per voxel.
    const Int corner = (cell[0] + cell[1] * stride[1] + cell[2] * stride[2]) * 3;
    const float* components = &gradients_.data()->x;
    auto lerp = [](Float a, Float b, Float t) { return a + t * (b - a); };
    simd::Vec3 g;
    Float* out[3] = {&g.x, &g.y, &g.z};
    for (int c = 0; c < 3; ++c) {
        auto at = [&](std::int32_t d) {
            return load_lanes(components + c, corner + d * 3);
        };
        Float c00 = lerp(at(0), at(step[0]), f[0]);
        Float c10 = lerp(at(step[1]), at(step[1] + step[0]), f[0]);
        Float c01 = lerp(at(step[2]), at(step[2] + step[0]), f[0]);
        Float c11 = lerp(at(step[2] + step[1]), at(step[2] + step[1] + step[0]), f[0]);
        *out[c] = lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2]);
    }
    return g;
}

static_assert(sizeof(Vec3f) == 3 * sizeof(float), "gradients are read as float triples");

}  // namespace volvis
