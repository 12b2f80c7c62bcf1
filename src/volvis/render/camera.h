// Camera: turns the scene's view settings into one ray per pixel, in world coordinates
// (the volume's voxel centres span [0, (dims - 1) * spacing]).
#pragma once

#include <array>
#include <limits>
#include <optional>

#include "volvis/scene/scene.h"
#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"

namespace volvis {

struct Ray {
    Vec3f origin;
    Vec3f direction;  // unit length
};

// A position in the image, in pixels (pixel centres at integers, row 0 at the top).
struct ImagePoint {
    float x = 0.f, y = 0.f;
};

class Camera {
  public:
    // `extent` is the world-space size of the volume box, (dims - 1) * spacing.
    Camera(const ViewSettings& view, Vec3f extent, int width, int height);

    // The ray through image position (x, y) in pixels: integer values are pixel centres,
    // row 0 is the top.
    Ray ray(float x, float y) const {
        Ray r;
        ray(x, y, r.origin, r.direction);
        return r;
    }
    // ray() for F = float, or for kLanes pixels at once (F = simd::Float).
    template <typename F>
    void ray(F x, F y, Vec3<F>& origin, Vec3<F>& direction) const;

    // The image position (x, y) in pixels of the world point p, as ray() maps positions
    // to rays; none for a point that a perspective view has at or behind its eye.
    std::optional<ImagePoint> image_position(Vec3f p) const;

    // A direction in the view's frame (x to the right, y up, z towards the viewer) in
    // world coordinates.
    Vec3f to_world(Vec3f view) const {
        return right_ * view.x + up_ * view.y - forward_ * view.z;
    }

    Vec3f forward() const { return forward_; }
    // The image's right: forward x up, or up x forward for a mirrored view.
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

template <typename F>
void Camera::ray(F x, F y, Vec3<F>& origin, Vec3<F>& direction) const {
    // Pixel centres map to (-1, 1) across the image plane; y grows downwards in the
    // image.
    F sx = (2.f * (x + 0.5f) / float(width_) - 1.f) * half_width_;
    F sy = (1.f - 2.f * (y + 0.5f) / float(height_)) * half_height_;
    // base + sx right + sy up, along axis a.
    auto offset = [&](Vec3f base, int a) {
        return base[a] + right_[a] * sx + up_[a] * sy;
    };
    if (projection_ == Projection::Orthographic) {
        // All rays start on the plane through the eye, so samples at equal distances
        // along the rays lie on common planes (no banding between neighbours).
        origin = {offset(eye_, 0), offset(eye_, 1), offset(eye_, 2)};
        direction = {F{} + forward_.x, F{} + forward_.y, F{} + forward_.z};
        return;
    }
    // Never zero: the offset on the plane is at right angles to `forward`.
    Vec3<F> d{offset(forward_, 0), offset(forward_, 1), offset(forward_, 2)};
    F length = simd::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    origin = {F{} + eye_.x, F{} + eye_.y, F{} + eye_.z};
    direction = {d.x / length, d.y / length, d.z / length};
}

// The orbit of `view` (its azimuth and elevation) about the axes `axes` instead of the
// world's x, y and z (axes[i] is the world direction of the orbit's axis i), as a LookAt
// for a camera of `extent`: at zero azimuth and elevation it looks along axes[1] with
// axes[2] up. The roll is left to the Camera, which applies it to look-ats too.
LookAt orbit_look_at(const ViewSettings& view, Vec3f extent,
                     const std::array<Vec3f, 3>& axes);

// Where the ray enters and leaves the box [lo, hi], and whether it meets it at all: for
// F = float, or for kLanes rays at once (F = simd::Float, a mask of the lanes that do).
template <typename F>
auto intersect_box(const Vec3<F>& origin, const Vec3<F>& direction, Vec3f lo, Vec3f hi,
                   F& t_enter, F& t_exit) {
    t_enter = F{} + 0.f;
    t_exit = F{} + std::numeric_limits<float>::infinity();
    using Mask = decltype(t_enter <= t_exit);  // bool, or simd::Mask
    Mask meets = t_enter <= t_exit;            // in every lane
    for (int a = 0; a < 3; ++a) {
        F o = origin[a], d = direction[a];
        // A ray parallel to a slab lies within it everywhere or nowhere: outside where it
        // lies below or above the slab, which it cannot both (compared with != so that
        // bools and masks take the same expression).
        auto parallel = d == 0.f;
        meets = simd::select(parallel & ((o < lo[a]) != (o > hi[a])), Mask{}, meets);
        F inv = 1.f / simd::select(parallel, F{} + 1.f, d);
        F t0 = (lo[a] - o) * inv, t1 = (hi[a] - o) * inv;
        t_enter = simd::select(parallel, t_enter, simd::max(t_enter, simd::min(t0, t1)));
        t_exit = simd::select(parallel, t_exit, simd::min(t_exit, simd::max(t0, t1)));
    }
    return Mask(meets & (t_enter <= t_exit));
}

}  // namespace volvis
