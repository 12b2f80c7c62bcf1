#include "volvis/viewer/trackball.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "volvis/render/camera.h"
#include "volvis/scene/scene_parameters.h"

namespace volvis::viewer {

namespace {

// Shoemake's sphere, continued outside radius 1/sqrt(2) by Bell's hyperbola so that drags
// far from the centre still turn smoothly (about the view axis).
Vec3f project_to_ball(ViewPoint p) {
    float r2 = p.x * p.x + p.y * p.y;
    float z = r2 <= 0.5f ? std::sqrt(1.f - r2) : 0.5f / std::sqrt(r2);
    return normalize(Vec3f(p.x, p.y, z));
}

// Rodrigues' rotation of v by `angle` radians about the unit vector `axis`.
Vec3f rotate_about(Vec3f v, Vec3f axis, float angle) {
    float c = std::cos(angle), s = std::sin(angle);
    return v * c + cross(axis, v) * s + axis * (dot(axis, v) * (1.f - c));
}

}  // namespace

ViewPoint Trackball::unmirrored(ViewPoint p) const {
    return settings_.mirror ? ViewPoint{-p.x, p.y} : p;
}

Trackball::Trackball(const ViewSettings& view, Vec3f extent)
    : extent_(extent), settings_(view) {
    Camera camera(view, extent, 1, 1);
    target_ = camera.target();
    forward_ = camera.forward();
    up_ = camera.up();
}

void Trackball::rotate(ViewPoint from, ViewPoint to) {
    Vec3f a = project_to_ball(unmirrored(from)), b = project_to_ball(unmirrored(to));
    Vec3f axis = cross(a, b);
    float sine = length(axis);
    if (sine < 1e-7f) return;
    float angle = std::atan2(sine, dot(a, b));
    // The axis in world space (view z points towards the viewer). Turning the volume one
    // way is turning the camera about the target the other way.
    Vec3f right = cross(forward_, up_);
    Vec3f world_axis = normalize(right * axis.x + up_ * axis.y - forward_ * axis.z);
    forward_ = normalize(rotate_about(forward_, world_axis, -angle));
    up_ = rotate_about(up_, world_axis, -angle);
    // Keep the basis orthonormal against rounding over many small drags.
    up_ = normalize(up_ - forward_ * dot(up_, forward_));
}

void Trackball::pan(ViewPoint from, ViewPoint to) {
    from = unmirrored(from), to = unmirrored(to);
    float scale = half_view_size();
    Vec3f right = cross(forward_, up_);
    target_ -= right * ((to.x - from.x) * scale) + up_ * ((to.y - from.y) * scale);
}

void Trackball::zoom(float clicks) {
    // Within the range the viewer shows zoom in, which lies within the scene file's.
    static const Slider& range = scene_parameter("view.zoom").slider;
    settings_.zoom =
        std::clamp(settings_.zoom * std::pow(1.1f, clicks), range.min, range.max);
}

void Trackball::reset(const ViewSettings& home) {
    ViewSettings view = home;
    view.projection = settings_.projection;
    view.field_of_view = settings_.field_of_view;
    *this = Trackball(view, extent_);
}

void Trackball::set_projection(Projection projection) {
    settings_.projection = projection;
}

float Trackball::eye_distance() const {
    // Where the renderer's own orbit camera stands for this projection: outside the volume
    // for orthographic views, far enough to see all of it for perspective ones.
    ViewSettings orbit;
    orbit.projection = settings_.projection;
    orbit.field_of_view = settings_.field_of_view;
    Camera camera(orbit, extent_, 1, 1);
    return length(camera.eye() - camera.target());
}

float Trackball::half_view_size() const {
    if (settings_.projection == Projection::Orthographic)
        return 0.5f * std::max(length(extent_), 1e-6f) / settings_.zoom;
    float half_angle = settings_.field_of_view * std::numbers::pi_v<float> / 360.f;
    return eye_distance() * std::tan(half_angle) / settings_.zoom;
}

ViewSettings Trackball::view() const {
    ViewSettings view;
    view.projection = settings_.projection;
    view.zoom = settings_.zoom;
    view.field_of_view = settings_.field_of_view;
    view.mirror = settings_.mirror;
    view.look_at = LookAt{target_ - forward_ * eye_distance(), target_, up_};
    return view;
}

}  // namespace volvis::viewer
