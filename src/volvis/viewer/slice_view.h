// SliceView: one of the three orthogonal slices beside the 3D view (as in 3D Slicer's
// four-up layout). It is a scene for the slicer integrator, so its pixels are the
// renderer's samples: an orthographic camera looking along a volume axis, its target on
// the slice through the cursor, the volume's box in that plane fitted to the image. It
// maps its image's pixels to world points on the slice and back, for the cross-hairs and
// for clicks that move the cursor.
#pragma once

#include "volvis/render/camera.h"
#include "volvis/scene/scene.h"

namespace volvis::viewer {

// The volume axis a slice is normal to: sagittal x, coronal y, axial z.
enum class SliceAxis { Sagittal, Coronal, Axial };

// "sagittal", "coronal", "axial".
const char* to_string(SliceAxis axis);

// The volume axes (unit, signed) along a slice image's right and up, and whether the
// image is mirrored (ViewSettings::mirror) as the 3D view's is: then it looks along
// right x up, else along up x right.
struct SliceOrientation {
    Vec3f right, up;
    bool mirror = false;
};

// Axial: +x right, +y up; coronal: +x right, +z up; sagittal: +y right, +z up.
SliceOrientation default_slice_orientation(SliceAxis axis);

// The slice turned as close to `camera`'s view as a slice can be, so that a volume
// shown upside down (a roll of 180 degrees) is also upside down in its slices: up along
// the in-plane axis nearest the camera's up (where the camera looks along the slice,
// the one nearest the direction towards the viewer), right along the other, signed so
// that the slice looks the way the camera does, and mirrored where the camera is.
SliceOrientation slice_orientation(SliceAxis axis, const Camera& camera);

class SliceView {
  public:
    // The slice normal to `axis` through `cursor` (world units, clamped into the box
    // [0, extent]) shown in an image of width x height pixels, turned as `orientation`
    // says. `scene` lends its interpolation, slicer colouring (and transfer function if
    // that uses it) and background, nothing else: a slice shows the whole plane, uncut.
    SliceView(const Scene& scene, Vec3f extent, SliceAxis axis,
              SliceOrientation orientation, Vec3f cursor, int width, int height);

    // What render() renders for this slice.
    const Scene& scene() const { return scene_; }
    SliceAxis axis() const { return axis_; }

    // The world point on the slice under image position `pixel` (pixel centres at
    // integers, row 0 at the top).
    Vec3f world_point(ImagePoint pixel) const;
    // The image position of world point p projected onto the slice.
    ImagePoint image_position(Vec3f p) const;

  private:
    Scene scene_;
    SliceAxis axis_;
    Camera camera_;
    float plane_;  // the slice's coordinate along its axis
};

}  // namespace volvis::viewer
