// Camera: turns the scene's view settings into one ray per pixel, in world coordinates
// (the volume's voxel centres span [0, (dims - 1) * spacing]).
#pragma once

#include "volvis/scene/scene.h"
#include "volvis/util/vecmath.h"

namespace volvis {

struct Ray {
    Vec3f origin;
    Vec3f direction;  // unit length
};

class Camera {
  public:
    // `extent` is the world-space size of the volume box, (dims - 1) * spacing.
    Camera(const ViewSettings& view, Vec3f extent, int width, int height);

    // The ray through image position (x, y) in pixels: integer values are pixel centres,
    // row 0 is the top.
    Ray ray(float x, float y) const;

    Vec3f forward() const { return forward_; }
    Vec3f right() const { return right_; }
    Vec3f up() const { return up_; }
    Vec3f target() const { return target_; }
    Vec3f eye() const { return eye_; }
    Projection projection() const { return projection_; }

  private:
    Projection projection_;
    Vec3f target_, eye_;
    Vec3f forward_, right_, up_;
    // Half the image plane's width and height: in world units for orthographic views, as
    // tangents of the half angles for perspective views.
    float half_width_, half_height_;
    int width_, height_;
};

// The default image size: square, as many pixels wide as the volume's diagonal is long in
// voxels of the smallest spacing.
int default_image_size(Vec3i dims, Vec3f spacing);

// Where the ray enters and leaves the box [lo, hi]; false if it misses it.
bool intersect_box(Vec3f origin, Vec3f direction, Vec3f lo, Vec3f hi, float& t_enter,
                   float& t_exit);

}  // namespace volvis
