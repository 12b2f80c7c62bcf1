#include "volvis/render/lighting_volume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "volvis/render/ambient_occlusion.h"
#include "volvis/render/frame.h"
#include "volvis/render/shading.h"
#include "volvis/render/shadows.h"
#include "volvis/util/thread_pool.h"
#include "volvis/volume/volume.h"

namespace volvis {

namespace {

// The node below q (node units, clamped to the grid) along an axis of n nodes, the node
// above it and the fraction of q between them.
float split(float q, int n, int& lower, int& upper) {
    q = std::clamp(q, 0.f, float(n - 1));
    lower = int(q);
    upper = std::min(lower + 1, n - 1);
    return q - float(lower);
}
simd::Float split(simd::Float q, int n, simd::Int& lower, simd::Int& upper) {
    using namespace simd;
    q = min(max(q, splat(0.f)), splat(float(n - 1)));
    lower = to_int(q);
    upper = min(lower + 1, splat(n - 1));
    return q - to_float(lower);
}

}  // namespace

NodeGrid NodeGrid::covering(Vec3i dims) {
    const int stride = std::max(
        1, (max_component(dims) - 1 + kMaxLightNodes - 2) / (kMaxLightNodes - 1));
    // A node for each stride of voxels about it: the last lies within half a stride of
    // the last voxel (beyond it, interpolation takes the last node's value).
    auto count = [stride](int voxels) { return (voxels - 1 + stride / 2) / stride + 1; };
    return NodeGrid({count(dims.x), count(dims.y), count(dims.z)}, stride);
}

float NodeGrid::interpolate(Vec3f p) const {
    const float inv = 1.f / float(stride);
    int x0, x1, y0, y1, z0, z1;
    const float fx = split(p.x * inv, nodes.x, x0, x1),
                fy = split(p.y * inv, nodes.y, y0, y1),
                fz = split(p.z * inv, nodes.z, z0, z1);
    auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
    auto row = [&](int y, int z) { return lerp(at(x0, y, z), at(x1, y, z), fx); };
    return lerp(lerp(row(y0, z0), row(y1, z0), fy), lerp(row(y0, z1), row(y1, z1), fy),
                fz);
}

simd::Float NodeGrid::interpolate(simd::Float x, simd::Float y, simd::Float z) const {
    using namespace simd;
    const float inv = 1.f / float(stride);
    Int x0, x1, y0, y1, z0, z1;
    const Float fx = split(x * inv, nodes.x, x0, x1),
                fy = split(y * inv, nodes.y, y0, y1),
                fz = split(z * inv, nodes.z, z0, z1);
    auto lerp = [](Float a, Float b, Float t) { return a + t * (b - a); };
    const int plane = nodes.x * nodes.y;
    auto row = [&](Int y, Int z) {
        const Int offset = y * nodes.x + z * plane;
        return lerp(load_lanes(values.data(), offset + x0),
                    load_lanes(values.data(), offset + x1), fx);
    };
    return lerp(lerp(row(y0, z0), row(y1, z0), fy), lerp(row(y0, z1), row(y1, z1), fy),
                fz);
}

NodeGrid optical_depths(const Frame& frame, const Volume& volume) {
    const Vec3i dims = volume.dims();
    NodeGrid depths = NodeGrid::covering(dims);
    const float opaque = -std::log(kOpaqueTransmittance);
    const bool iso = frame.scene.mode == RenderMode::Isosurface;
    const float iso_value = iso ? *frame.scene.iso.value : 0.f;
    std::vector<float> table;
    if (!iso)
        for (int i = 0; i < LookupTable1D::kSize; ++i)
            table.push_back(std::min(-std::log1p(-frame.lut.entry(i).a), opaque));
    // Voxel v along an axis belongs to node (v + stride / 2) / stride (NodeGrid::covering()).
    const int s = depths.stride;
    auto node_of = [s](int v) { return (v + s / 2) / s; };
    std::vector<int> column(std::size_t(dims.x));
    for (int x = 0; x < dims.x; ++x) column[std::size_t(x)] = node_of(x);
    auto voxels_of = [&](int node, int voxels) {
        return std::min(node * s - s / 2 + s, voxels) - std::max(node * s - s / 2, 0);
    };
    auto depth_of = [&](float v) {
        return iso ? (v > iso_value ? opaque : 0.f)
                   : table[std::size_t(frame.lut.index(v))];
    };
    visit_voxel_type(volume.type(), [&](auto type) {
        using T = decltype(type);
        const T* voxels = volume.data<T>();
        // Integer voxels take their depths from a table over every value of T.
        constexpr bool kByValue = std::is_integral_v<T>;
        constexpr int kLowest = kByValue ? int(std::numeric_limits<T>::lowest()) : 0;
        std::vector<float> by_value;
        if constexpr (kByValue)
            for (int v = kLowest; v <= int(std::numeric_limits<T>::max()); ++v)
                by_value.push_back(depth_of(float(v)));
        parallel_ranges(depths.nodes.z, [&](int k_begin, int k_end) {
            // The sums of a plane of nodes, row by row of voxels.
            std::vector<double> sums(std::size_t(depths.nodes.x) * depths.nodes.y);
            for (int k = k_begin; k < k_end; ++k) {
                std::fill(sums.begin(), sums.end(), 0.0);
                for (int z = std::max(k * s - s / 2, 0);
                     z < std::min(k * s - s / 2 + s, dims.z); ++z)
                    for (int y = 0; y < dims.y; ++y) {
                        const T* row = voxels + volume.index(0, y, z);
                        double* row_sums =
                            sums.data() + std::size_t(node_of(y)) * depths.nodes.x;
                        for (int x = 0; x < dims.x; ++x) {
                            float depth;
                            if constexpr (kByValue)
                                depth = by_value[std::size_t(int(row[x]) - kLowest)];
                            else
                                depth = depth_of(row[x]);
                            row_sums[column[std::size_t(x)]] += depth;
                        }
                    }
                const int count_z = voxels_of(k, dims.z);
                for (int j = 0; j < depths.nodes.y; ++j)
                    for (int i = 0; i < depths.nodes.x; ++i)
                        depths.at(i, j, k) =
                            float(sums[std::size_t(j) * depths.nodes.x + i] /
                                  double(voxels_of(i, dims.x) * voxels_of(j, dims.y) *
                                         count_z));
            }
        });
    });
    return depths;
}

LightingVolume::LightingVolume(const Frame& frame, const Volume& volume) {
    const ShadingSettings& shading = frame.scene.shading;
    const NodeGrid depths = optical_depths(frame, volume);
    factors_ = NodeGrid(depths.nodes, depths.stride);
    std::fill(factors_.values.begin(), factors_.values.end(), 1.f);
    if (shading.shadows.enabled) {
        ShadowLight light{frame.camera.to_world(light_direction(shading.light)), {}};
        if (shading.light.distance > 0.f) {
            // Whole-volume frames only (render() refuses parts), so the voxels' extent
            // is the frame's.
            const Vec3f spacing = volume.spacing();
            const Vec3f extent = Vec3f(volume.dims() - Vec3i(1, 1, 1)) * spacing;
            const Vec3f world = extent * 0.5f + light.to_light * (shading.light.distance *
                                                                  0.5f * length(extent));
            light.position = world / spacing;
        }
        const NodeGrid transmittance =
            shadow_transmittance(depths, volume.dims(), volume.spacing(), light);
        const float s = shading.shadows.strength;
        for (std::size_t n = 0; n < factors_.values.size(); ++n)
            factors_.values[n] *= 1.f - s * (1.f - transmittance.values[n]);
    }
    if (shading.ambient_occlusion.strength > 0.f) {
        const NodeGrid occlusion =
            ambient_occlusion(depths, shading.ambient_occlusion.radius);
        const float a = shading.ambient_occlusion.strength;
        for (std::size_t n = 0; n < factors_.values.size(); ++n)
            factors_.values[n] *= 1.f - a * occlusion.values[n];
    }
}

}  // namespace volvis
