// Frame: everything a frame's rays need that does not depend on the pixel, set up once
// per render() call, and the small types every integrator shares: a ray's segment
// through the volume and what a ray yields.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>

#include "volvis/render/brick_classification.h"
#include "volvis/render/camera.h"
#include "volvis/render/lookup_tables.h"
#include "volvis/render/min_max_grid.h"
#include "volvis/render/render_options.h"
#include "volvis/sample/filters.h"
#include "volvis/sample/gradient_field.h"
#include "volvis/scene/scene.h"

namespace volvis {

class LightingVolume;

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

// A well-mixed hash of the pixel, mapped to [0, 1): the jitter of a ray depends on
// nothing but its pixel, so images do not change with the thread count.
inline float pixel_hash(int x, int y) {
    std::uint32_t h = std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return float(h >> 8) * (1.f / 16777216.f);
}

inline Rgba premultiplied(Rgb c, float a) { return {c.r * a, c.g * a, c.b * a, a}; }

// What the slicer and MIP show of value v: grey over `range` (opaque), or the colour of
// the transfer function's table entry.
inline Rgba value_color(float v, bool use_transfer_function, const LookupTable1D& lut,
                        ValueRange range) {
    if (!use_transfer_function) {
        float span = range.max - range.min;
        float g = span > 0.f ? std::clamp((v - range.min) / span, 0.f, 1.f) : 0.f;
        return {g, g, g, 1.f};
    }
    const Rgba& c = lut.entry(lut.index(v));
    return premultiplied(c.rgb(), c.a);
}

// What one ray yields: its colour, and the world distance along it to the first visible
// sample (the surface, the maximum, the slice), infinite where nothing is visible.
struct Pixel {
    Rgba color;
    float depth = std::numeric_limits<float>::infinity();
};

// A ray clipped to the box, in index space, parametrised by world distance t.
struct Segment {
    Vec3f origin, direction;  // the whole volume's index space
    Vec3f to_eye;             // world space, unit length
    float t_enter, t_exit;
    // Where the volume's voxel (0, 0, 0) lies in the whole volume's (Frame::part_offset;
    // 0 but for parts). Positions are found in the whole volume's space and moved by it,
    // so that a part samples where the whole volume does, to the last bit.
    Vec3f offset{0.f, 0.f, 0.f};
    // Whether t_enter and t_exit lie on the outer faces of what is rendered, not on a
    // face a part shares with another brick (Frame::part): MIP samples the outer faces.
    bool entry_face = true, exit_face = true;
    // Where the ray enters through a clipping plane's or the crop box's face: its world
    // normal, unit length; zero elsewhere.
    Vec3f cut_normal{0.f, 0.f, 0.f};
    Vec3f at(float t) const { return (origin + direction * t) - offset; }
};

struct Frame {
    const Scene& scene;  // resolved (resolve_scene())
    Camera camera;
    Vec3f inv_spacing;
    IndexBox box;
    float step;        // between samples, world units
    float step_ratio;  // step over the reference step (one voxel of the smallest spacing)
    float tolerance;   // bisection tolerance, world units
    ValueRange range;
    const GradientField* gradients = nullptr;  // null when the mode does not shade
    float max_gradient = 0.f;
    LookupTable1D lut{};
    LookupTable2D lut2d{};
    // Empty-space skipping: the volume's bricks and what the mode knows of each.
    std::shared_ptr<const MinMaxGrid> grid{};
    const BrickClassification* bricks = nullptr;
    bool packets = true;  // whether the modes that have packets trace them
    // Whether the voxel offsets fit 32-bit lanes (packet_offsets_fit()): the filters then
    // take simd::Int offsets, else simd::Long ones.
    bool packet_offsets_fit = true;
    Grid voxels{Vec3i(1, 1, 1)};  // the volume's cells, as the filters find them
    // What the tri-linear packet filter reads the cells from where the mode takes them
    // (mip_uses_voxel_pairs()), else null.
    const VoxelPairs* voxel_pairs = nullptr;
    // Rendering a part of a larger volume (RenderOptions::part): `box` and `whole` (the
    // whole volume's box) are in the whole volume's index space, where the rays are
    // clipped, and the samples are taken in the part's, `part_offset` below it.
    bool part = false;
    IndexBox whole{};
    Vec3f part_offset{0.f, 0.f, 0.f};
    // What shadows and ambient occlusion scale the shaded colours by, or null where
    // the scene has neither (ShadingSettings::lit_by_volume()).
    const LightingVolume* lighting = nullptr;
    bool mip_values = false;          // RenderOptions::mip_values
    const Image* in_front = nullptr;  // RenderOptions::in_front
    // Path tracing: samples [first_sample, first_sample + sample_count) of each pixel,
    // summed onto the sums of the samples before in `sums_before` (null: onto zero).
    const Image* sums_before = nullptr;
    int first_sample = 0, sample_count = 0;
};

}  // namespace volvis
