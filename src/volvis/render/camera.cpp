#include "volvis/render/camera.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace volvis {

namespace {

float radians(float degrees) { return degrees * std::numbers::pi_v<float> / 180.f; }

}  // namespace

Camera::Camera(const ViewSettings& view, Vec3f extent, int width, int height)
    : projection_(view.projection), width_(width), height_(height) {
    float diagonal = std::max(length(extent), 1e-6f);
    if (view.look_at) {
        target_ = view.look_at->target;
        forward_ = normalize(view.look_at->target - view.look_at->eye);
        right_ = normalize(cross(forward_, view.look_at->up));
        if (length(right_) == 0.f)
            right_ = normalize(cross(forward_, Vec3f(0.f, 1.f, 0.f)));
        up_ = cross(right_, forward_);
    } else {
        // Orbit: written out rather than composed from rotations so that the basis stays
        // exact (and well defined) at elevation +-90 degrees.
        target_ = extent * 0.5f;
        float az = radians(view.azimuth), el = radians(view.elevation);
        forward_ = {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                    -std::sin(el)};
        right_ = {std::cos(az), -std::sin(az), 0.f};
        up_ = {std::sin(az) * std::sin(el), std::cos(az) * std::sin(el), std::cos(el)};
    }
    if (view.roll != 0.f) {
        float r = radians(view.roll), c = std::cos(r), s = std::sin(r);
        Vec3f right = right_ * c + up_ * s, up = up_ * c - right_ * s;
        right_ = right, up_ = up;
    }
    // The shorter image side spans the view; the longer one shows more.
    float aspect_w = width >= height ? float(width) / float(height) : 1.f;
    float aspect_h = width >= height ? 1.f : float(height) / float(width);
    if (projection_ == Projection::Orthographic) {
        float half = 0.5f * diagonal / view.zoom;
        half_width_ = half * aspect_w, half_height_ = half * aspect_h;
        eye_ = view.look_at ? view.look_at->eye : target_ - forward_ * diagonal;
    } else {
        float tan_half = std::tan(radians(view.field_of_view) * 0.5f) / view.zoom;
        half_width_ = tan_half * aspect_w, half_height_ = tan_half * aspect_h;
        // Far enough that the volume's bounding sphere fits the unzoomed field of view.
        float distance = 0.5f * diagonal / std::sin(radians(view.field_of_view) * 0.5f);
        eye_ = view.look_at ? view.look_at->eye : target_ - forward_ * distance;
    }
}

Ray Camera::ray(float x, float y) const {
    // Pixel centres map to (-1, 1) across the image plane; y grows downwards in the
    // image.
    float sx = (2.f * (x + 0.5f) / float(width_) - 1.f) * half_width_;
    float sy = (1.f - 2.f * (y + 0.5f) / float(height_)) * half_height_;
    if (projection_ == Projection::Orthographic) {
        // All rays start on the plane through the eye, so samples at equal distances
        // along the rays lie on common planes (no banding between neighbours).
        return {eye_ + right_ * sx + up_ * sy, forward_};
    }
    return {eye_, normalize(forward_ + right_ * sx + up_ * sy)};
}

int default_image_size(Vec3i dims, Vec3f spacing) {
    Vec3f extent = Vec3f(dims - Vec3i(1, 1, 1)) * spacing;
    return std::max(1, int(std::ceil(length(extent) / min_component(spacing))));
}

bool intersect_box(Vec3f origin, Vec3f direction, Vec3f lo, Vec3f hi, float& t_enter,
                   float& t_exit) {
    t_enter = 0.f;
    t_exit = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (direction[a] == 0.f) {
            if (origin[a] < lo[a] || origin[a] > hi[a]) return false;
            continue;
        }
        float inv = 1.f / direction[a];
        float t0 = (lo[a] - origin[a]) * inv, t1 = (hi[a] - origin[a]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        t_enter = std::max(t_enter, t0);
        t_exit = std::min(t_exit, t1);
    }
    return t_enter <= t_exit;
}

}  // namespace volvis
