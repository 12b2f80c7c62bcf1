#include "volvis/render/camera.h"

#include <gtest/gtest.h>

namespace volvis {
namespace {

void expect_near(Vec3f a, Vec3f b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(Camera, DefaultOrbitLooksAlongYWithZUp) {
    Camera camera(ViewSettings{}, {40, 40, 40}, 64, 64);
    expect_near(camera.forward(), {0, 1, 0});
    expect_near(camera.right(), {1, 0, 0});
    expect_near(camera.up(), {0, 0, 1});
    expect_near(camera.target(), {20, 20, 20});
}

TEST(Camera, AzimuthAndElevationTurnTheView) {
    ViewSettings view;
    view.azimuth = 90.f;
    expect_near(Camera(view, {10, 10, 10}, 8, 8).forward(), {1, 0, 0});
    view.azimuth = 0.f;
    view.elevation = 90.f;  // from straight above, looking down
    Camera top(view, {10, 10, 10}, 8, 8);
    expect_near(top.forward(), {0, 0, -1});
    expect_near(top.up(), {0, 1, 0});
    view.elevation = 0.f;
    view.roll = 90.f;
    Camera rolled(view, {10, 10, 10}, 8, 8);
    expect_near(rolled.right(), {0, 0, 1});
    expect_near(rolled.up(), {-1, 0, 0});
}

TEST(Camera, OrthographicRaysAreParallelAndSpanTheDiagonal) {
    Vec3f extent{30, 40, 0};  // diagonal 50
    Camera camera(ViewSettings{}, extent, 100, 100);
    Ray a = camera.ray(0, 0), b = camera.ray(99, 99), c = camera.ray(49.5f, 49.5f);
    expect_near(a.direction, camera.forward());
    expect_near(b.direction, camera.forward());
    // The centre of the image looks at the target.
    Vec3f to_target = camera.target() - c.origin;
    expect_near(normalize(to_target), camera.forward());
    // Pixel centres 0 and 99 lie 99/100 of the 50-unit-wide view apart.
    EXPECT_NEAR(dot(b.origin - a.origin, camera.right()), 49.5f, 1e-4f);
    EXPECT_NEAR(dot(a.origin - b.origin, camera.up()), 49.5f, 1e-4f);
}

TEST(Camera, ZoomNarrowsTheView) {
    ViewSettings view;
    view.zoom = 2.f;
    Camera camera(view, {30, 40, 0}, 100, 100);
    EXPECT_NEAR(dot(camera.ray(99, 0).origin - camera.ray(0, 0).origin, camera.right()),
                49.5f / 2.f, 1e-4f);
}

TEST(Camera, PerspectiveRaysStartAtTheEye) {
    ViewSettings view;
    view.projection = Projection::Perspective;
    view.field_of_view = 60.f;
    Camera camera(view, {10, 10, 10}, 64, 48);
    for (Vec3f pixel : {Vec3f(0, 0, 0), Vec3f(63, 47, 0), Vec3f(20, 30, 0)}) {
        Ray r = camera.ray(pixel.x, pixel.y);
        expect_near(r.origin, camera.eye());
        EXPECT_NEAR(length(r.direction), 1.f, 1e-5f);
    }
    // The top and bottom edges of the image are 60 degrees apart.
    Ray top = camera.ray(31.5f, -0.5f), bottom = camera.ray(31.5f, 47.5f);
    EXPECT_NEAR(std::acos(dot(top.direction, bottom.direction)) * 180.f / 3.14159265f,
                60.f, 1e-3f);
    // The eye sees the whole bounding sphere: it lies outside it.
    EXPECT_GT(length(camera.eye() - camera.target()), length(Vec3f(10, 10, 10)) / 2.f);
}

TEST(Camera, LookAtIsHonoured) {
    ViewSettings view;
    view.look_at = LookAt{{5, 5, -20}, {5, 5, 5}, {0, 1, 0}};
    Camera camera(view, {10, 10, 10}, 16, 16);
    expect_near(camera.forward(), {0, 0, 1});
    expect_near(camera.up(), {0, 1, 0});
    expect_near(camera.eye(), {5, 5, -20});
}

TEST(Camera, AMirroredViewIsTheImageFlippedLeftRight) {
    const Vec3f extent{30, 20, 10};
    const int width = 64, height = 48;
    for (Projection projection : {Projection::Orthographic, Projection::Perspective}) {
        SCOPED_TRACE(to_string(projection));
        ViewSettings view;
        view.projection = projection;
        view.azimuth = 25.f;
        view.elevation = 15.f;
        ViewSettings mirrored = view;
        mirrored.mirror = true;
        const Camera plain(view, extent, width, height),
            flipped(mirrored, extent, width, height);
        expect_near(flipped.right(), -plain.right());
        expect_near(flipped.up(), plain.up());
        expect_near(flipped.eye(), plain.eye());
        // Pixel x of the flipped image is pixel width - 1 - x of the plain one.
        for (ImagePoint pixel :
             {ImagePoint{0.f, 0.f}, ImagePoint{10.f, 30.f}, ImagePoint{63.f, 47.f}}) {
            const Ray a = flipped.ray(pixel.x, pixel.y);
            const Ray b = plain.ray(float(width - 1) - pixel.x, pixel.y);
            expect_near(a.origin, b.origin, 1e-4f);
            expect_near(a.direction, b.direction);
        }
        for (Vec3f p : {Vec3f{0, 0, 0}, Vec3f{30, 5, 2}, Vec3f{12, 20, 10}}) {
            const std::optional<ImagePoint> a = flipped.image_position(p);
            const std::optional<ImagePoint> b = plain.image_position(p);
            ASSERT_TRUE(a && b);
            EXPECT_NEAR(a->x, float(width - 1) - b->x, 1e-3f);
            EXPECT_NEAR(a->y, b->y, 1e-3f);
        }
    }
}

TEST(Camera, RollTurnsAMirroredImageAsItTurnsThePlainOne) {
    // The mirror comes before the roll: a roll of 90 degrees brings the top of the
    // volume (+z) to the image's right either way, and what the mirror put on the left
    // (+x) then lies at the top, where the plain image's right (+x) lies at the bottom.
    ViewSettings view;
    view.roll = 90.f;
    expect_near(Camera(view, {10, 10, 10}, 8, 8).right(), {0, 0, 1});
    expect_near(Camera(view, {10, 10, 10}, 8, 8).up(), {-1, 0, 0});
    view.mirror = true;
    expect_near(Camera(view, {10, 10, 10}, 8, 8).right(), {0, 0, 1});
    expect_near(Camera(view, {10, 10, 10}, 8, 8).up(), {1, 0, 0});
}

TEST(IntersectBox, ClipsRaysToTheBox) {
    float t0, t1;
    ASSERT_TRUE(intersect_box({-5, 1, 1}, {1, 0, 0}, {0, 0, 0}, {4, 4, 4}, t0, t1));
    EXPECT_FLOAT_EQ(t0, 5.f);
    EXPECT_FLOAT_EQ(t1, 9.f);
    EXPECT_FALSE(intersect_box({-5, 6, 1}, {1, 0, 0}, {0, 0, 0}, {4, 4, 4}, t0, t1));
    EXPECT_FALSE(intersect_box({5, 1, 1}, {1, 0, 0}, {0, 0, 0}, {4, 4, 4}, t0, t1));
    ASSERT_TRUE(intersect_box({2, 2, 2}, {0, 0, -1}, {0, 0, 0}, {4, 4, 4}, t0, t1));
    EXPECT_FLOAT_EQ(t0, 0.f);  // starting inside
    EXPECT_FLOAT_EQ(t1, 2.f);
}

// Sixteen rays at once are the sixteen single rays, lane by lane, in both projections
// and for rays along the axes (which intersect_box() treats apart), to the rounding of
// the multiply-adds, which the compiler may fuse differently.
TEST(Camera, PacketRaysAndTheirBoxIntervalsAreTheSingleOnes) {
    for (Projection projection : {Projection::Orthographic, Projection::Perspective})
        for (float azimuth : {0.f, 33.f, 90.f}) {
            ViewSettings view;
            view.projection = projection;
            view.azimuth = azimuth;
            view.elevation = azimuth == 33.f ? 21.f : 0.f;
            const Vec3f extent{63, 47, 31};
            Camera camera(view, extent, 37, 29);
            // A grid of 4 x 4 pixels, as many packets as that takes.
            int met = 0;
            for (int first = 0; first < 16; first += simd::kLanes) {
                simd::Float x, y;
                for (int i = 0; i < simd::kLanes; ++i) {
                    const int n = first + i;
                    x[i] = float(n % 4) * 11.f - 0.5f, y[i] = float(n / 4) * 9.f + 0.25f;
                }
                Vec3<simd::Float> origin, direction;
                camera.ray(x, y, origin, direction);
                simd::Float t_enter, t_exit;
                simd::Mask meets =
                    intersect_box(origin, direction, {0, 0, 0}, extent, t_enter, t_exit);
                for (int i = 0; i < simd::kLanes; ++i) {
                    Ray r = camera.ray(x[i], y[i]);
                    expect_near(r.origin, {origin.x[i], origin.y[i], origin.z[i]}, 1e-4f);
                    expect_near(r.direction,
                                {direction.x[i], direction.y[i], direction.z[i]}, 1e-6f);
                    float t0, t1;
                    bool single =
                        intersect_box(r.origin, r.direction, {0, 0, 0}, extent, t0, t1);
                    ASSERT_EQ(single, meets[i] != 0) << i;
                    if (!single) continue;
                    ++met;
                    EXPECT_NEAR(t0, t_enter[i], 1e-4f);
                    EXPECT_NEAR(t1, t_exit[i], 1e-4f);
                }
            }
            EXPECT_GT(met, 0);
        }
}

TEST(IntersectBox, ARayAlongAFaceMeetsTheBoxAndOneBesideItDoesNot) {
    float t0, t1;
    ASSERT_TRUE(intersect_box({0, -1, 4}, {0, 1, 0}, {0, 0, 0}, {4, 4, 4}, t0, t1));
    EXPECT_FLOAT_EQ(t0, 1.f);
    EXPECT_FLOAT_EQ(t1, 5.f);
    EXPECT_FALSE(intersect_box({-0.01f, -1, 2}, {0, 1, 0}, {0, 0, 0}, {4, 4, 4}, t0, t1));
}

}  // namespace
}  // namespace volvis
