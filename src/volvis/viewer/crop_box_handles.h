// The crop box's handles on the 3D view: one at the centre of each of its six faces,
// which a drag moves along the face's axis. Positions are image pixels of the camera the
// view renders with (pixel centres at integers, row 0 at the top).
#pragma once

#include <array>
#include <optional>

#include "volvis/render/camera.h"
#include "volvis/scene/scene.h"

namespace volvis::viewer {

// A face of the box: the one at its lower or upper bound along `axis` (0 x, 1 y, 2 z).
struct CropFace {
    int axis = 0;
    bool upper = false;
    bool operator==(const CropFace&) const = default;
};

// The six faces, lower x first, in the order of the handles below.
std::array<CropFace, 6> crop_faces();

// The image position of each face's centre, none where a perspective camera has it at or
// behind its eye.
std::array<std::optional<ImagePoint>, 6> crop_handle_positions(const Camera& camera,
                                                               const CropBox& box);

// The face whose handle lies nearest `at` within `radius` pixels, if any.
std::optional<CropFace> pick_crop_handle(const Camera& camera, const CropBox& box,
                                         ImagePoint at, float radius);

// Opposite faces stay this share of the volume's extent apart: a crop box must hold
// some of the volume (scene files reject an empty one).
constexpr float kMinCropShare = 0.01f;

// The box with `face` moved by the mouse's motion from `from` to `to`: along its axis by
// as much as the motion's component along that axis's direction in the image (nothing
// when the view looks along the axis). The face stays within [0, extent] and
// kMinCropShare of the extent from the opposite face.
CropBox drag_crop_face(const Camera& camera, CropBox box, CropFace face, ImagePoint from,
                       ImagePoint to, Vec3f extent);

}  // namespace volvis::viewer
