#include "volvis/volume/ct_phantom.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

// The signed distance, roughly in units of p, by which p lies inside the ellipsoid with
// centre c and half axes r (negative outside): the radial distance scaled by the smallest
// half axis, which is exact for spheres and good enough for the soft edges below.
float inside(Vec3f p, Vec3f c, Vec3f r) {
    Vec3f q = (p - c) / r;
    return (1.f - length(q)) * min_component(r);
}

// 0 outside, 1 inside, a smooth ramp about `width` wide across the boundary (about two
// voxels at the sizes benchmarked), so the field has no staircase to alias.
float edge(float distance, float width) {
    float t = std::clamp(distance / width + 0.5f, 0.f, 1.f);
    return t * t * (3.f - 2.f * t);
}

// A uniform value in [-1, 1) from the voxel index; each seed gives an independent field.
float voxel_noise(int x, int y, int z, std::uint32_t seed = 0) {
    std::uint32_t h = std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u ^
                      std::uint32_t(z) * 0xcb1ab31fu ^ seed * 0x9e3779b9u;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return float(h >> 8) * (2.f / 16777216.f) - 1.f;
}

constexpr float kSoftTissue = 0.35f, kBrain = 0.42f, kFluid = 0.30f, kBone = 0.85f,
                kDense = 1.f;
constexpr float kEdge = 0.015f;

}  // namespace

float ct_like(Vec3f p) {
    // Layers from the outside in; each later one replaces what lies under it.
    float v = 0.f;
    auto layer = [&v](float distance, float value) {
        float w = edge(distance, kEdge);
        v = v + w * (value - v);
    };
    const Vec3f centre{0.f, 0.f, 0.05f};
    layer(inside(p, centre, {0.72f, 0.86f, 0.82f}), kSoftTissue);  // skin and scalp
    layer(inside(p, centre, {0.66f, 0.80f, 0.76f}), kBone);        // skull
    layer(inside(p, centre, {0.60f, 0.74f, 0.70f}), kBrain);       // brain
    layer(inside(p, {-0.12f, 0.05f, 0.12f}, {0.06f, 0.24f, 0.10f}),
          kFluid);  // ventricles
    layer(inside(p, {0.12f, 0.05f, 0.12f}, {0.06f, 0.24f, 0.10f}), kFluid);
    // Neck and spine below the skull, jaw in front.
    layer(inside(p, {0.f, 0.1f, -0.85f}, {0.34f, 0.34f, 0.40f}), kSoftTissue);
    layer(inside(p, {0.f, 0.22f, -0.85f}, {0.09f, 0.09f, 0.38f}), kBone);
    layer(inside(p, {0.f, -0.55f, -0.45f}, {0.42f, 0.28f, 0.10f}), kBone);
    // Small dense inclusions (calcifications, fillings).
    layer(inside(p, {0.25f, -0.3f, 0.3f}, {0.03f, 0.03f, 0.03f}), kDense);
    layer(inside(p, {-0.2f, -0.65f, -0.42f}, {0.04f, 0.03f, 0.03f}), kDense);
    layer(inside(p, {0.2f, -0.65f, -0.42f}, {0.04f, 0.03f, 0.03f}), kDense);
    return v;
}

Volume make_ct_like(int n) { return make_ct_like(n, n > 256); }

Volume make_ct_like(int n, bool wide, float body_noise) {
    Volume volume({n, n, n}, wide ? VoxelType::UInt16 : VoxelType::UInt8);
    const float full_scale = wide ? 4095.f : 255.f, noise = 0.02f * full_scale;
    auto fill = [&]<typename T>(T* out, int z0, int z1) {
        for (int z = z0; z < z1; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    auto coordinate = [n](int i) {
                        return -1.f + 2.f * i / float(n - 1);
                    };
                    const float field =
                        ct_like({coordinate(x), coordinate(y), coordinate(z)});
                    const float body = std::min(field / kSoftTissue, 1.f);
                    float v = field * full_scale +
                              noise * (0.5f + 0.5f * voxel_noise(x, y, z)) +
                              body * body_noise * full_scale * voxel_noise(x, y, z, 1);
                    out[volume.index(x, y, z)] = T(std::clamp(v + 0.5f, 0.f, full_scale));
                }
    };
    // Slabs of z planes on all cores: a 512^3 volume takes seconds on one.
    parallel_ranges(n, [&](int z0, int z1) {
        if (wide)
            fill(volume.data<std::uint16_t>(), z0, z1);
        else
            fill(volume.data<std::uint8_t>(), z0, z1);
    });
    volume.update_range();
    return volume;
}

}  // namespace volvis
