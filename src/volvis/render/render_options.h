// What a caller asks of a render() call beyond the scene, and what it learns back.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>

#include "volvis/util/vecmath.h"

namespace volvis {

// An axis-aligned box in voxel index space, for rendering part of a volume (a brick).
struct IndexBox {
    Vec3f lo, hi;
};

struct RenderOptions {
    int threads = 0;  // 0: every core
    // Set to abandon the frame early; the image of an abandoned frame is transparent.
    const std::atomic<bool>* cancel = nullptr;
    // Render only this part of the volume: the image is then the premultiplied partial
    // image that sort-last compositing combines with the other parts' images.
    std::optional<IndexBox> brick;
    // Also record each pixel's depth: the world distance from the ray's origin to its
    // first visible sample (see Image::depth).
    bool depth = false;
    // Step over bricks that cannot contribute (see MinMaxGrid). The image is the same
    // either way; off is for tests and benchmarks that show that and what it gains.
    bool empty_space_skipping = true;
    // Trace every ray alone: the modes' scalar integrators, the reference the tests
    // compare the packets with. The images agree to the filters' rounding.
    bool packets = true;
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
