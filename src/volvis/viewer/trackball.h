// Trackball: turns mouse drags in the view into the scene's camera (ViewSettings). Left drag
// rotates as a virtual trackball (Shoemake's arcball with Bell's hyperbolic rim), right drag
// pans, the wheel zooms. In a mirrored view (ViewSettings::mirror) the volume still turns
// and moves the way the mouse does.
#pragma once

#include "volvis/scene/scene.h"
#include "volvis/util/vecmath.h"

namespace volvis::viewer {

// A point in the view, normalised so that the shorter side of the view spans [-1, 1] about
// its centre; x grows to the right and y upwards.
struct ViewPoint {
    float x = 0.f, y = 0.f;
};

class Trackball {
  public:
    // Starts from `view` (orbit or look-at) of a volume whose box is `extent` in world
    // units.
    Trackball(const ViewSettings& view, Vec3f extent);

    // Turns the volume as if the mouse dragged a ball in front of it from `from` to `to`.
    void rotate(ViewPoint from, ViewPoint to);
    // Moves the volume with the mouse: the point under `from` ends up under `to`, at the
    // depth of the rotation centre.
    void pan(ViewPoint from, ViewPoint to);
    // Each click of the wheel magnifies by 10 % (negative clicks shrink).
    void zoom(float clicks);
    // Back to `home` (for a volume the viewer opened, the view it opened with); keeps the
    // projection and the field of view.
    void reset(const ViewSettings& home);
    void set_projection(Projection projection);

    // The camera as a look-at view, with the eye where the renderer's orbit camera would
    // put it for this projection; zoom, projection, field of view and mirror carried
    // over.
    ViewSettings view() const;

  private:
    // Half the shorter side of the view, in world units, at the depth of the target.
    float half_view_size() const;
    float eye_distance() const;
    // The point of the unmirrored image that the view shows at `p` (a mirrored image is
    // the unmirrored one flipped left-right), which the drags turn and move.
    ViewPoint unmirrored(ViewPoint p) const;

    Vec3f extent_;
    ViewSettings settings_;  // projection, zoom, field of view and mirror
    Vec3f target_, forward_, up_;
};

}  // namespace volvis::viewer
