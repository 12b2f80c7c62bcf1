#include "volvis/viewer/slice_view.h"

#include <algorithm>
#include <cmath>

namespace volvis::viewer {

namespace {

// The axis (0 x, 1 y, 2 z) a unit axis vector lies along.
int axis_of(Vec3f v) { return std::abs(v.x) > 0.5f ? 0 : std::abs(v.y) > 0.5f ? 1 : 2; }

Vec3f unit(int axis, float sign) {
    Vec3f v{0.f, 0.f, 0.f};
    v[axis] = sign < 0.f ? -1.f : 1.f;
    return v;
}

// The direction the slice's camera looks along (see SliceOrientation).
Vec3f view_direction(const SliceOrientation& o) {
    return o.mirror ? cross(o.right, o.up) : cross(o.up, o.right);
}

Scene make_slice_scene(const Scene& scene, Vec3f extent, SliceAxis axis,
                       SliceOrientation orientation, Vec3f cursor, int width,
                       int height) {
    int normal_axis = int(axis);
    Vec3f forward = view_direction(orientation);
    // Only what the slicer reads, so that edits of anything else (the camera, shading,
    // a transfer function the slicer does not use) leave the slice's scene unchanged.
    Scene slice;
    slice.mode = RenderMode::Slicer;
    slice.sampling.interpolation = scene.sampling.interpolation;
    slice.sampling.cubic_a = scene.sampling.cubic_a;
    slice.slicer = scene.slicer;
    if (scene.slicer.use_transfer_function)
        slice.transfer_function = scene.transfer_function;
    slice.image = {width, height, scene.image.background};
    Vec3f target = extent * 0.5f;
    target[normal_axis] = std::clamp(cursor[normal_axis], 0.f, extent[normal_axis]);
    float diagonal = std::max(length(extent), 1e-6f);
    ViewSettings& view = slice.view;
    view = ViewSettings{};
    view.look_at = LookAt{target - forward * diagonal, target, orientation.up};
    view.mirror = orientation.mirror;
    // The camera spans the diagonal over the shorter image side at zoom 1; zoom so that
    // the box's side along each image axis fits that axis (a sliver of margin).
    float shorter = float(std::min(width, height));
    float fit = std::max(extent[axis_of(orientation.right)] * shorter / float(width),
                         extent[axis_of(orientation.up)] * shorter / float(height));
    view.zoom = diagonal / (1.02f * std::max(fit, 1e-6f));
    return slice;
}

}  // namespace

const char* to_string(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Sagittal:
            return "sagittal";
        case SliceAxis::Coronal:
            return "coronal";
        case SliceAxis::Axial:
            break;
    }
    return "axial";
}

SliceOrientation default_slice_orientation(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Sagittal:
            return {{0.f, 1.f, 0.f}, {0.f, 0.f, 1.f}};
        case SliceAxis::Coronal:
            return {{1.f, 0.f, 0.f}, {0.f, 0.f, 1.f}};
        case SliceAxis::Axial:
            break;
    }
    return {{1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}};
}

SliceOrientation slice_orientation(SliceAxis axis, const Camera& camera) {
    int normal = int(axis), a = (normal + 1) % 3, b = (normal + 2) % 3;
    // Up: the in-plane axis nearest the camera's up, or, if the camera's up is (nearly)
    // the slice's normal, nearest the direction towards the viewer.
    Vec3f hint = camera.up();
    if (std::max(std::abs(hint[a]), std::abs(hint[b])) < 0.5f) hint = -camera.forward();
    int up = std::abs(hint[a]) >= std::abs(hint[b]) ? a : b, right = up == a ? b : a;
    // A mirrored camera's right is up x forward.
    const bool mirror = dot(cross(camera.up(), camera.forward()), camera.right()) > 0.f;
    SliceOrientation o{unit(right, camera.right()[right]), unit(up, hint[up]), mirror};
    // Looking along the camera's view direction, not against it (which mirrors).
    if (dot(view_direction(o), camera.forward()) < 0.f) o.right = -o.right;
    return o;
}

SliceView::SliceView(const Scene& scene, Vec3f extent, SliceAxis axis,
                     SliceOrientation orientation, Vec3f cursor, int width, int height)
    : scene_(make_slice_scene(scene, extent, axis, orientation, cursor, width, height)),
      axis_(axis),
      camera_(scene_.view, extent, width, height),
      plane_(scene_.view.look_at->target[int(axis)]) {}

Vec3f SliceView::world_point(ImagePoint pixel) const {
    Vec3f p = camera_.ray(pixel.x, pixel.y).origin;  // on the plane through the eye
    p[int(axis_)] = plane_;
    return p;
}

ImagePoint SliceView::image_position(Vec3f p) const {
    p[int(axis_)] = plane_;
    // Orthographic, so every point has a position.
    return *camera_.image_position(p);
}

}  // namespace volvis::viewer
