#include "volvis/viewer/trackball.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "volvis/render/camera.h"

namespace volvis::viewer {
namespace {

void expect_near(Vec3f a, Vec3f b, float eps = 1e-4f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

const Vec3f kExtent{40.f, 40.f, 40.f};

TEST(Trackball, UntouchedViewMatchesTheOrbitCamera) {
    ViewSettings orbit;
    orbit.azimuth = 30.f;
    orbit.elevation = 20.f;
    orbit.roll = 10.f;
    Camera expected(orbit, kExtent, 8, 8);
    Camera actual(Trackball(orbit, kExtent).view(), kExtent, 8, 8);
    expect_near(actual.eye(), expected.eye());
    expect_near(actual.forward(), expected.forward());
    expect_near(actual.up(), expected.up());
    expect_near(actual.right(), expected.right());
}

TEST(Trackball, HorizontalDragTurnsAboutTheUpAxis) {
    Trackball ball(ViewSettings{}, kExtent);
    ball.rotate({0.f, 0.f}, {0.5f, 0.f});
    Camera camera(ball.view(), kExtent, 8, 8);
    expect_near(camera.up(), {0, 0, 1});
    expect_near(camera.target(), {20, 20, 20});
    // Dragging the front of the volume to the right turns it as if the camera, looking
    // along +y at first, had walked round to the volume's left (-x): it looks along +x.
    EXPECT_GT(camera.forward().x, 0.1f);
    EXPECT_NEAR(length(camera.eye() - camera.target()),
                length(Camera(ViewSettings{}, kExtent, 8, 8).eye() - camera.target()),
                1e-3f);
}

TEST(Trackball, VerticalDragTurnsAboutTheRightAxis) {
    Trackball ball(ViewSettings{}, kExtent);
    ball.rotate({0.f, 0.f}, {0.f, 0.5f});
    Camera camera(ball.view(), kExtent, 8, 8);
    expect_near(camera.right(), {1, 0, 0});
    // Dragging up tips the top away: the camera now looks up at the volume from below.
    EXPECT_GT(camera.forward().z, 0.1f);
}

TEST(Trackball, DragThereAndBackRestoresTheView) {
    Trackball ball(ViewSettings{}, kExtent);
    ViewSettings before = ball.view();
    ball.rotate({0.1f, 0.2f}, {0.6f, -0.3f});
    ball.rotate({0.6f, -0.3f}, {0.1f, 0.2f});
    ViewSettings after = ball.view();
    expect_near(after.look_at->eye, before.look_at->eye, 1e-3f);
    expect_near(after.look_at->up, before.look_at->up);
}

TEST(Trackball, PanMovesTheTargetWithTheMouse) {
    Trackball ball(ViewSettings{}, kExtent);
    // Orthographic, zoom 1: half the view's shorter side is half the diagonal.
    float half = 0.5f * length(kExtent);
    ball.pan({0.f, 0.f}, {0.5f, 0.f});
    // The volume follows the mouse to the right, so the target moves left (-x).
    expect_near(ball.view().look_at->target, {20.f - 0.5f * half, 20.f, 20.f});
    ball.pan({0.f, 0.f}, {0.f, -0.25f});
    expect_near(ball.view().look_at->target,
                {20.f - 0.5f * half, 20.f, 20.f + 0.25f * half});
}

// The pixel of a square image of `size` pixels at the view point p.
ImagePoint pixel_of(ViewPoint p, int size) {
    return {(p.x + 1.f) * 0.5f * float(size) - 0.5f,
            (1.f - p.y) * 0.5f * float(size) - 0.5f};
}

void expect_at(std::optional<ImagePoint> actual, ImagePoint expected) {
    ASSERT_TRUE(actual);
    EXPECT_NEAR(actual->x, expected.x, 1e-2f);
    EXPECT_NEAR(actual->y, expected.y, 1e-2f);
}

TEST(Trackball, ThePointOnTheBallFollowsTheMouseMirroredOrNot) {
    // The ball fills the view's shorter side: its radius is half the diagonal at zoom 1.
    // The point of the volume under the mouse on the ball ends up under the mouse, on the
    // screen as the image shows it, also where the image is mirrored.
    const int size = 100;
    const float radius = 0.5f * length(kExtent);
    const ViewPoint from{0.1f, 0.2f}, to{0.4f, -0.1f};
    for (bool mirror : {false, true}) {
        SCOPED_TRACE(mirror ? "mirrored" : "unmirrored");
        ViewSettings view;
        view.azimuth = 30.f;
        view.roll = 20.f;
        view.mirror = mirror;
        Trackball ball(view, kExtent);
        const Camera before(ball.view(), kExtent, size, size);
        const float z = std::sqrt(1.f - from.x * from.x - from.y * from.y);
        const Vec3f grabbed =
            before.target() + before.to_world({from.x, from.y, z}) * radius;
        expect_at(before.image_position(grabbed), pixel_of(from, size));
        ball.rotate(from, to);
        const Camera after(ball.view(), kExtent, size, size);
        EXPECT_EQ(ball.view().mirror, mirror);
        expect_at(after.image_position(grabbed), pixel_of(to, size));
    }
}

TEST(Trackball, PanMovesTheVolumeWithTheMouseMirroredOrNot) {
    const int size = 100;
    const float half = 0.5f * length(kExtent);
    const ViewPoint from{-0.2f, 0.1f}, to{0.3f, 0.25f};
    for (bool mirror : {false, true}) {
        SCOPED_TRACE(mirror ? "mirrored" : "unmirrored");
        ViewSettings view;
        view.azimuth = -40.f;
        view.mirror = mirror;
        Trackball ball(view, kExtent);
        const Camera before(ball.view(), kExtent, size, size);
        const Vec3f grabbed =
            before.target() + before.to_world({from.x, from.y, 0.f}) * half;
        ball.pan(from, to);
        expect_at(Camera(ball.view(), kExtent, size, size).image_position(grabbed),
                  pixel_of(to, size));
    }
}

TEST(Trackball, WheelZoomsAndStaysWithinBounds) {
    Trackball ball(ViewSettings{}, kExtent);
    ball.zoom(1.f);
    EXPECT_NEAR(ball.view().zoom, 1.1f, 1e-6f);
    ball.zoom(-2.f);
    EXPECT_NEAR(ball.view().zoom, 1.f / 1.1f, 1e-6f);
    ball.zoom(1000.f);
    EXPECT_EQ(ball.view().zoom, 1000.f);
}

TEST(Trackball, ResetRestoresTheHomeViewAndKeepsTheProjection) {
    Trackball ball(ViewSettings{}, kExtent);
    ball.set_projection(Projection::Perspective);
    ball.rotate({0.f, 0.f}, {0.4f, 0.3f});
    ball.pan({0.f, 0.f}, {0.3f, 0.3f});
    ball.zoom(3.f);
    ViewSettings home;
    home.azimuth = 180.f;  // the side a volume may open from (opening_view.h)
    ball.reset(home);
    ViewSettings view = ball.view();
    EXPECT_EQ(view.projection, Projection::Perspective);
    EXPECT_EQ(view.zoom, 1.f);
    ViewSettings orbit = home;
    orbit.projection = Projection::Perspective;
    expect_near(view.look_at->eye, Camera(orbit, kExtent, 8, 8).eye(), 1e-3f);
    expect_near(view.look_at->target, {20, 20, 20});
    // From behind: the eye on the far side in y.
    EXPECT_GT(view.look_at->eye.y, 20.f);
}

TEST(Trackball, PerspectiveEyeStandsWhereTheOrbitCameraWould) {
    ViewSettings orbit;
    orbit.projection = Projection::Perspective;
    orbit.field_of_view = 45.f;
    expect_near(Trackball(orbit, kExtent).view().look_at->eye,
                Camera(orbit, kExtent, 8, 8).eye(), 1e-3f);
}

}  // namespace
}  // namespace volvis::viewer
