#include "volvis/scene/resolve_scene.h"

#include <algorithm>
#include <cmath>

namespace volvis {

int default_image_size(Vec3i dims, Vec3f spacing) {
    Vec3f extent = Vec3f(dims - Vec3i(1, 1, 1)) * spacing;
    return std::max(1, int(std::ceil(length(extent) / min_component(spacing))));
}

Scene resolve_scene(const Scene& scene, const Volume& volume) {
    return resolve_scene(scene, volume.dims(), volume.spacing(), volume.range());
}

Scene resolve_scene(const Scene& scene, Vec3i dims, Vec3f spacing, ValueRange range) {
    Scene resolved = scene;
    if (resolved.image.width <= 0 || resolved.image.height <= 0) {
        int size = default_image_size(dims, spacing);
        resolved.image.width = resolved.image.height = size;
    }
    if (resolved.transfer_function.empty())
        resolved.transfer_function = transfer_function_preset("tudelft", range);
    if (resolved.transfer_function_2d.empty()) {
        float span = range.max - range.min;
        TriangleWidget widget;
        widget.base = range.min + 0.75f * span;
        widget.radius = std::max(0.25f * span, 1e-6f);
        widget.opacity = 0.3f;
        resolved.transfer_function_2d = TransferFunction2D({widget});
    }
    if (!resolved.iso.value) resolved.iso.value = 0.5f * (range.min + range.max);
    return resolved;
}

}  // namespace volvis
