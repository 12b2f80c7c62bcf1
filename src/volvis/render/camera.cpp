#include "volvis/render/camera.h"

#include <cmath>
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
    // Before the roll, so that a roll turns the mirrored image as it turns the unmirrored
    // one.
    if (view.mirror) right_ = -right_;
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

std::optional<ImagePoint> Camera::image_position(Vec3f p) const {
    const Vec3f d = p - eye_;
    float sx = dot(d, right_), sy = dot(d, up_);
    if (projection_ == Projection::Perspective) {
        const float depth = dot(d, forward_);
        if (!(depth > 0.f)) return std::nullopt;
        sx /= depth, sy /= depth;
    }
    return ImagePoint{(sx / half_width_ + 1.f) * 0.5f * float(width_) - 0.5f,
                      (1.f - sy / half_height_) * 0.5f * float(height_) - 0.5f};
}

LookAt orbit_look_at(const ViewSettings& view, Vec3f extent,
                     const std::array<Vec3f, 3>& axes) {
    ViewSettings orbit = view;
    orbit.look_at.reset();
    orbit.roll = 0.f;
    const Camera camera(orbit, extent, 1, 1);  // the orbit about the world's axes
    auto along_axes = [&](Vec3f v) {
        return normalize(axes[0] * v.x + axes[1] * v.y + axes[2] * v.z);
    };
    const Vec3f forward = along_axes(camera.forward());
    const float distance = length(camera.eye() - camera.target());
    return LookAt{camera.target() - forward * distance, camera.target(),
                  along_axes(camera.up())};
}

}  // namespace volvis
