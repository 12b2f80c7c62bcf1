#include "volvis/scene/resolve_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "volvis/render/camera.h"

namespace volvis {

int default_image_size(Vec3i dims, Vec3f spacing) {
    Vec3f extent = Vec3f(dims - Vec3i(1, 1, 1)) * spacing;
    return std::max(1, int(std::ceil(length(extent) / min_component(spacing))));
}

ViewSettings anatomical_view(const ViewSettings& view, Vec3i dims, Vec3f spacing,
                             const Orientation& orientation) {
    std::optional<std::array<Vec3d, 3>> patient =
        patient_axes_in_volume(orientation.axes);
    if (view.look_at || !patient) return view;
    const std::array<Vec3f, 3> axes{Vec3f((*patient)[0]), Vec3f((*patient)[1]),
                                    Vec3f((*patient)[2])};
    // Volumes stored along L, P and S already orbit the patient's axes.
    if (axes[0] == Vec3f(1.f, 0.f, 0.f) && axes[1] == Vec3f(0.f, 1.f, 0.f) &&
        axes[2] == Vec3f(0.f, 0.f, 1.f))
        return view;
    ViewSettings anatomical = view;
    anatomical.look_at =
        orbit_look_at(view, Vec3f(dims - Vec3i(1, 1, 1)) * spacing, axes);
    // The orbit puts the image's right along forward x up, the patient's right where the
    // patient's axes are left-handed in the volume's frame: the mirror puts the left
    // there again (and a mirror asked for flips that image).
    anatomical.mirror = view.mirror != left_handed(orientation.axes);
    return anatomical;
}

namespace {

// The view of a volume known by its dimensions, spacing and orientation: anatomical_view()
// in a patient's frame, `view` itself otherwise.
ViewSettings resolved_view(const ViewSettings& view, Vec3i dims, Vec3f spacing,
                           const std::optional<Orientation>& orientation) {
    if (!orientation || !orientation->patient) return view;
    return anatomical_view(view, dims, spacing, *orientation);
}

}  // namespace

ViewSettings resolve_view(const ViewSettings& view, const Volume& volume) {
    return resolved_view(view, volume.dims(), volume.spacing(), volume.orientation());
}

Scene resolve_scene(const Scene& scene, const Volume& volume) {
    return resolve_scene(scene, volume.dims(), volume.spacing(), volume.range(),
                         volume.orientation());
}

Scene resolve_scene(const Scene& scene, Vec3i dims, Vec3f spacing, ValueRange range,
                    const std::optional<Orientation>& orientation) {
    Scene resolved = scene;
    resolved.view = resolved_view(resolved.view, dims, spacing, orientation);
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
