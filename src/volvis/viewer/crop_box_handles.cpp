#include "volvis/viewer/crop_box_handles.h"

#include <algorithm>
#include <cmath>

namespace volvis::viewer {

namespace {

Vec3f face_centre(const CropBox& box, CropFace face) {
    Vec3f centre = (box.min + box.max) * 0.5f;
    centre[face.axis] = face.upper ? box.max[face.axis] : box.min[face.axis];
    return centre;
}

}  // namespace

std::array<CropFace, 6> crop_faces() {
    return {CropFace{0, false}, CropFace{0, true},  CropFace{1, false},
            CropFace{1, true},  CropFace{2, false}, CropFace{2, true}};
}

std::array<std::optional<ImagePoint>, 6> crop_handle_positions(const Camera& camera,
                                                               const CropBox& box) {
    std::array<std::optional<ImagePoint>, 6> positions;
    std::array<CropFace, 6> faces = crop_faces();
    for (int i = 0; i < 6; ++i)
        positions[i] = camera.image_position(face_centre(box, faces[i]));
    return positions;
}

std::optional<CropFace> pick_crop_handle(const Camera& camera, const CropBox& box,
                                         ImagePoint at, float radius) {
    std::optional<CropFace> nearest;
    float nearest_distance = radius;
    std::array<std::optional<ImagePoint>, 6> positions =
        crop_handle_positions(camera, box);
    for (int i = 0; i < 6; ++i) {
        if (!positions[i]) continue;
        float distance = std::hypot(positions[i]->x - at.x, positions[i]->y - at.y);
        if (distance <= nearest_distance)
            nearest_distance = distance, nearest = crop_faces()[i];
    }
    return nearest;
}

CropBox drag_crop_face(const Camera& camera, CropBox box, CropFace face, ImagePoint from,
                       ImagePoint to, Vec3f extent) {
    // The image motion of one world unit along the axis, at the face's centre.
    Vec3f centre = face_centre(box, face), step{0.f, 0.f, 0.f};
    step[face.axis] = 1.f;
    std::optional<ImagePoint> a = camera.image_position(centre),
                              b = camera.image_position(centre + step);
    if (!a || !b) return box;
    float dx = b->x - a->x, dy = b->y - a->y, pixels_per_unit = dx * dx + dy * dy;
    // Under a pixel of motion per 100 world units: the view looks along the axis.
    if (pixels_per_unit < 1e-4f) return box;
    float moved = ((to.x - from.x) * dx + (to.y - from.y) * dy) / pixels_per_unit;
    int axis = face.axis;
    float gap = kMinCropShare * extent[axis];
    if (face.upper)
        box.max[axis] =
            std::clamp(box.max[axis] + moved, std::min(box.min[axis] + gap, extent[axis]),
                       extent[axis]);
    else
        box.min[axis] =
            std::clamp(box.min[axis] + moved, 0.f, std::max(box.max[axis] - gap, 0.f));
    return box;
}

}  // namespace volvis::viewer
