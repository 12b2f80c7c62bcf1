#include "volvis/render/shadows.h"

#include <cmath>
#include <limits>

#include "volvis/util/thread_pool.h"

namespace volvis {

namespace {

// The world distance from p (index space, inside [0, hi]) along `velocity` (index units
// per world unit) to the box's faces.
float distance_to_exit(Vec3f p, Vec3f velocity, Vec3f hi) {
    float t = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (velocity[a] > 0.f) t = std::min(t, (hi[a] - p[a]) / velocity[a]);
        if (velocity[a] < 0.f) t = std::min(t, -p[a] / velocity[a]);
    }
    return t;
}

}  // namespace

NodeGrid shadow_transmittance(const NodeGrid& depths, Vec3i dims, Vec3f spacing,
                              const ShadowLight& light) {
    NodeGrid transmittance(depths.nodes, depths.stride);
    const Vec3f hi(dims - Vec3i(1, 1, 1));
    const Vec3f inv_spacing = Vec3f(1.f, 1.f, 1.f) / spacing;
    // A step of one stride of the smallest spacing crosses a stride of reference steps.
    const float step = float(depths.stride) * min_component(spacing);
    const float depth_per_step = float(depths.stride);
    const float opaque = -std::log(kOpaqueTransmittance) / depth_per_step;
    parallel_ranges(depths.nodes.z, [&](int k_begin, int k_end) {
        for (int k = k_begin; k < k_end; ++k)
            for (int j = 0; j < depths.nodes.y; ++j)
                for (int i = 0; i < depths.nodes.x; ++i) {
                    // The last nodes may lie beyond the volume: their paths start at its
                    // face.
                    const Vec3f p = min(Vec3f(Vec3i(i, j, k) * depths.stride), hi);
                    Vec3f to_light = light.to_light;
                    float end = std::numeric_limits<float>::infinity();
                    if (light.position) {
                        const Vec3f towards = (*light.position - p) * spacing;
                        end = length(towards);
                        to_light = normalize(towards);
                    }
                    const Vec3f velocity = to_light * inv_spacing;
                    end = std::min(end, distance_to_exit(p, velocity, hi));
                    // A path that has let no more through than an opaque voxel does
                    // stops, as rays terminate early: T is then below
                    // kOpaqueTransmittance.
                    float depth = 0.f;
                    for (int n = kShadowStart; depth < opaque; ++n) {
                        const float t = float(n) * step;
                        if (!(t < end)) break;
                        depth += depths.interpolate(p + velocity * t);
                    }
                    transmittance.at(i, j, k) = std::exp(-depth * depth_per_step);
                }
    });
    return transmittance;
}

}  // namespace volvis
