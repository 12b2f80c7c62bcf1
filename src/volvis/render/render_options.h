// What a caller asks of a render() call beyond the scene, and what it learns back.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>

#include "volvis/render/image.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

// An axis-aligned box in voxel index space, for rendering part of a volume (a brick).
struct IndexBox {
    Vec3f lo, hi;
};

// A volume that is part of a larger one (a brick of it and the ghost voxels around it,
// as sort-last rendering hands each process): what the frame must take from the whole
// rather than from the part. The camera frames the whole volume, the transfer-function
// tables, the grey scale and the MIP levels span its range, and the 2D transfer function
// and the enhancements divide by its largest gradient magnitude, so that every part
// renders with the same frame and the parts' images composite to the whole's.
struct VolumePart {
    Vec3i offset{0, 0, 0};  // the whole volume's index of the part's voxel (0, 0, 0)
    Vec3i whole_dims{1, 1, 1};
    ValueRange whole_range;
    float whole_max_gradient = 0.f;  // GradientField::max_magnitude() of the whole
};

// Progressive path tracing (RenderMode::PathTrace): per pixel the sum of the samples
// taken so far (premultiplied colour and opacity), to which each frame adds more. A
// frame of samples [n, n + k) adds them to the sums of the n before in order, so that
// the sums are the same to the bit however the samples were split into frames.
struct SampleAccumulation {
    Image sum;
    int samples = 0;  // per pixel
};

struct RenderOptions {
    int threads = 0;  // 0: every core
    // Set to abandon the frame early; the image of an abandoned frame is transparent.
    const std::atomic<bool>* cancel = nullptr;
    // Render only this part of the volume: the image is then the premultiplied partial
    // image that sort-last compositing combines with the other parts' images.
    std::optional<IndexBox> brick;
    // The volume rendered is this part of a larger one. `brick` is then in the whole
    // volume's index space, the scene must be resolved for the whole volume
    // (resolve_scene()), and the rays take the samples on the common planes t = k step
    // that lie in the brick, a sample on a face the brick shares with another brick
    // going to the brick behind that face: the bricks of a volume take each of its
    // samples once. Isosurfaces also take the one or two samples before a shared face
    // through which a ray enters, so that a crossing between the last sample in front
    // of it and the first behind it is found (the part must hold them: ghost voxels).
    std::optional<VolumePart> part;
    // Compositing and 2D transfer functions of a part: the image of the parts in front
    // of it (premultiplied, the scene's size), from whose pixels the rays continue, so
    // that the parts rendered one after another in visibility order give the whole
    // volume's image bit for bit. A ray that the parts in front made opaque takes no
    // sample here.
    const Image* in_front = nullptr;
    // MIP: each pixel holds its ray's maximum value in r (a = 1; transparent where the
    // ray took no sample) rather than its colour, for compositing parts by maximum;
    // color_mip_values() then gives the colours.
    bool mip_values = false;
    // Also record each pixel's depth: the world distance from the ray's origin to its
    // first visible sample (see Image::depth).
    bool depth = false;
    // Step over bricks that cannot contribute (see MinMaxGrid). The image is the same
    // either way; off is for tests and benchmarks that show that and what it gains.
    bool empty_space_skipping = true;
    // Trace every ray alone: the modes' scalar integrators, the reference the tests
    // compare the packets with. The images agree to the filters' rounding.
    bool packets = true;
    // Path tracing: the samples per pixel the frame takes, 0 for the scene's
    // (PathTraceSettings::samples).
    int samples = 0;
    // Path tracing: the sums the frame adds its samples to, numbered on from those the
    // sums hold, its image being their mean; it must be empty (no samples) or of the
    // scene's image size, and is left as it was if the frame is cancelled. Null: the
    // frame's samples alone, from the first.
    SampleAccumulation* accumulation = nullptr;
    // 64-bit voxel offsets also where 32 bits hold, for the tests of the path that larger
    // volumes take. The images are the same either way.
    bool wide_offsets = false;
};

struct RenderStats {
    std::uint64_t rays = 0;     // rays that hit the volume
    std::uint64_t samples = 0;  // volume samples evaluated, bisection steps included
    double milliseconds = 0.0;
    bool cancelled = false;
};

}  // namespace volvis
