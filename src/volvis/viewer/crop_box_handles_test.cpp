#include "volvis/viewer/crop_box_handles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volvis::viewer {
namespace {

// The default orbit view looks along +y with z up: world x runs to the right and z up
// the image, and the orthographic image's shorter side spans the box's diagonal.
constexpr Vec3f kExtent{10.f, 10.f, 10.f};
constexpr int kSize = 100;
const float kUnitsPerPixel = std::sqrt(300.f) / float(kSize);

Camera front_camera() { return Camera(ViewSettings{}, kExtent, kSize, kSize); }
CropBox whole_box() { return {{0.f, 0.f, 0.f}, kExtent}; }

TEST(CropBoxHandles, HandlesSitAtTheFaceCentres) {
    auto positions = crop_handle_positions(front_camera(), whole_box());
    // Upper x: the right edge of the box's image, halfway up; the box is 10 units of a
    // view 17.3 wide, centred.
    float half_box = 5.f / kUnitsPerPixel;
    EXPECT_NEAR(positions[1]->x, 49.5f + half_box, 1e-3f);
    EXPECT_NEAR(positions[1]->y, 49.5f, 1e-3f);
    EXPECT_NEAR(positions[5]->y, 49.5f - half_box, 1e-3f);  // upper z on top
    // Both y faces project onto the centre, seen head on.
    EXPECT_NEAR(positions[2]->x, 49.5f, 1e-3f);
    EXPECT_NEAR(positions[3]->y, 49.5f, 1e-3f);
}

TEST(CropBoxHandles, APickTakesTheNearestHandleWithinTheRadius) {
    Camera camera = front_camera();
    auto positions = crop_handle_positions(camera, whole_box());
    ImagePoint near_upper_x{positions[1]->x - 3.f, positions[1]->y + 2.f};
    EXPECT_EQ(pick_crop_handle(camera, whole_box(), near_upper_x, 6.f),
              (CropFace{0, true}));
    EXPECT_EQ(pick_crop_handle(camera, whole_box(), {5.f, 95.f}, 6.f), std::nullopt);
}

TEST(CropBoxHandles, ADragMovesTheFaceAlongItsAxisByTheMotionInWorldUnits) {
    Camera camera = front_camera();
    // Upper x face dragged 10 pixels left (and a little down, which does not count).
    CropBox box = drag_crop_face(camera, whole_box(), {0, true}, {80.f, 50.f},
                                 {70.f, 53.f}, kExtent);
    EXPECT_NEAR(box.max.x, 10.f - 10.f * kUnitsPerPixel, 1e-3f);
    EXPECT_EQ(box.min, whole_box().min);
    EXPECT_FLOAT_EQ(box.max.y, 10.f);
    // Lower z face dragged 20 pixels up: z grows upwards in the image.
    box = drag_crop_face(camera, whole_box(), {2, false}, {50.f, 90.f}, {50.f, 70.f},
                         kExtent);
    EXPECT_NEAR(box.min.z, 20.f * kUnitsPerPixel, 1e-3f);
    // Seen along y, a y face does not move.
    EXPECT_EQ(drag_crop_face(camera, whole_box(), {1, true}, {50.f, 50.f}, {90.f, 10.f},
                             kExtent),
              whole_box());
}

TEST(CropBoxHandles, FacesStayInTheVolumeAndDoNotPassEachOther) {
    Camera camera = front_camera();
    CropBox box = drag_crop_face(camera, whole_box(), {0, false}, {20.f, 50.f},
                                 {500.f, 50.f}, kExtent);
    EXPECT_FLOAT_EQ(box.min.x, box.max.x - kMinCropShare * kExtent.x);
    box = drag_crop_face(camera, whole_box(), {0, false}, {20.f, 50.f}, {-500.f, 50.f},
                         kExtent);
    EXPECT_FLOAT_EQ(box.min.x, 0.f);
    box = drag_crop_face(camera, whole_box(), {2, true}, {50.f, 20.f}, {50.f, -500.f},
                         kExtent);
    EXPECT_FLOAT_EQ(box.max.z, 10.f);
}

}  // namespace
}  // namespace volvis::viewer
