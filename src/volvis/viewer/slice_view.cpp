#include "volvis/viewer/slice_view.h"

#include <algorithm>

namespace volvis::viewer {

namespace {

struct SliceFrame {
    Vec3f forward, up;
    int right_axis, up_axis;  // the volume axes along the image's right and up
};

// Right = forward x up, as the camera builds it: axial looks down -z, coronal along +y,
// sagittal along -x.
SliceFrame slice_frame(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Sagittal:
            return {{-1.f, 0.f, 0.f}, {0.f, 0.f, 1.f}, 1, 2};
        case SliceAxis::Coronal:
            return {{0.f, 1.f, 0.f}, {0.f, 0.f, 1.f}, 0, 2};
        case SliceAxis::Axial:
            break;
    }
    return {{0.f, 0.f, -1.f}, {0.f, 1.f, 0.f}, 0, 1};
}

Scene make_slice_scene(const Scene& scene, Vec3f extent, SliceAxis axis, Vec3f cursor,
                       int width, int height) {
    SliceFrame frame = slice_frame(axis);
    int normal_axis = int(axis);
    Scene slice = scene;
    slice.mode = RenderMode::Slicer;
    slice.clip = {};
    slice.image.width = width;
    slice.image.height = height;
    Vec3f target = extent * 0.5f;
    target[normal_axis] = std::clamp(cursor[normal_axis], 0.f, extent[normal_axis]);
    float diagonal = std::max(length(extent), 1e-6f);
    ViewSettings& view = slice.view;
    view = ViewSettings{};
    view.look_at = LookAt{target - frame.forward * diagonal, target, frame.up};
    // The camera spans the diagonal over the shorter image side at zoom 1; zoom so that
    // the box's side along each image axis fits that axis (a sliver of margin).
    float shorter = float(std::min(width, height));
    float fit = std::max(extent[frame.right_axis] * shorter / float(width),
                         extent[frame.up_axis] * shorter / float(height));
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

SliceView::SliceView(const Scene& scene, Vec3f extent, SliceAxis axis, Vec3f cursor,
                     int width, int height)
    : scene_(make_slice_scene(scene, extent, axis, cursor, width, height)),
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
