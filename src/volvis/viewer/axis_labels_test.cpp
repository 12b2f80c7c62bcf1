#include "volvis/viewer/axis_labels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "volvis/render/camera.h"
#include "volvis/scene/resolve_scene.h"

namespace volvis::viewer {
namespace {

using Labels = std::array<std::string, 3>;

Orientation with_axes(std::array<Vec3d, 3> axes) {
    Orientation orientation;
    orientation.axes = axes;
    return orientation;
}

TEST(OrientationAxisLabels, NameTheVolumeAxesWithoutPatientOrientation) {
    EXPECT_EQ(orientation_axis_labels(std::nullopt), (Labels{"x", "y", "z"}));
    // A frame that the file names without anatomy (NRRD's scanner-xyz).
    Orientation scanner;
    scanner.patient = false;
    EXPECT_EQ(orientation_axis_labels(scanner), (Labels{"x", "y", "z"}));
}

TEST(OrientationAxisLabels, NameWherePositiveAxesPointInThePatient) {
    // DICOM's LPS: i towards the left, j posterior, k superior.
    EXPECT_EQ(orientation_axis_labels(with_axes({{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}})),
              (Labels{"L", "P", "S"}));
    // NIfTI's usual RAS, in LPS: i towards -x (right), j towards -y (anterior).
    EXPECT_EQ(orientation_axis_labels(with_axes({{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}})),
              (Labels{"R", "A", "S"}));
    // A coronal acquisition: i left, j inferior (rows run down the patient), k their
    // cross product, posterior.
    EXPECT_EQ(orientation_axis_labels(with_axes({{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}})),
              (Labels{"L", "I", "P"}));
}

TEST(OrientationAxisLabels, NameObliqueAxesByTheClosestPatientAxis) {
    // RAS turned 35 degrees about the superior axis: i points mostly right, partly
    // anterior, j mostly anterior, partly left; the tilt about the left axis (20 degrees)
    // leaves k mostly superior.
    const double a = 35.0 * std::numbers::pi / 180.0, t = 20.0 * std::numbers::pi / 180.0;
    const Vec3d i{-std::cos(a), -std::sin(a), 0.0};
    const Vec3d j{std::sin(a) * std::cos(t), -std::cos(a) * std::cos(t), std::sin(t)};
    const Vec3d k = cross(i, j);
    EXPECT_GT(k.z, 0.9);
    EXPECT_EQ(orientation_axis_labels(with_axes({{i, j, k}})), (Labels{"R", "A", "S"}));
    // Past 45 degrees about the superior axis i points more anterior than right, and j
    // more left than anterior.
    const double b = 60.0 * std::numbers::pi / 180.0;
    EXPECT_EQ(orientation_axis_labels(with_axes({{{-std::cos(b), -std::sin(b), 0.0},
                                                  {std::sin(b), -std::cos(b), 0.0},
                                                  {0.0, 0.0, 1.0}}})),
              (Labels{"A", "L", "S"}));
}

TEST(OrientationAxisLabels, TheMarkersLettersPointWhereTheImageShowsThem) {
    // The 3D view draws each volume axis along the camera's right and up, labelled with
    // these letters. In the anatomical view the patient's left lies on the image's right
    // and superior up, mirrored frames (LAS, RPS) included: so must L and S on the
    // marker (or R and I, pointing the other way).
    const Vec3i dims{20, 16, 12};
    const Vec3f spacing{1.f, 1.5f, 2.f};
    for (std::array<Vec3d, 3> axes :
         {std::array<Vec3d, 3>{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
          std::array<Vec3d, 3>{{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}},
          std::array<Vec3d, 3>{{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}},
          std::array<Vec3d, 3>{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
          std::array<Vec3d, 3>{{{0, 1, 0}, {0, 0, -1}, {1, 0, 0}}}}) {
        const Orientation orientation = with_axes(axes);
        const Labels labels = orientation_axis_labels(orientation);
        SCOPED_TRACE(labels[0] + labels[1] + labels[2]);
        const ViewSettings view =
            anatomical_view(ViewSettings{}, dims, spacing, orientation);
        const Camera camera(view, Vec3f(dims - Vec3i(1, 1, 1)) * spacing, 64, 64);
        float left_across = 0.f, superior_up = 0.f;
        for (int a = 0; a < 3; ++a) {
            const std::string& l = labels[std::size_t(a)];
            left_across += camera.right()[a] * (l == "L" ? 1.f : l == "R" ? -1.f : 0.f);
            superior_up += camera.up()[a] * (l == "S" ? 1.f : l == "I" ? -1.f : 0.f);
        }
        EXPECT_NEAR(left_across, 1.f, 1e-5f);
        EXPECT_NEAR(superior_up, 1.f, 1e-5f);
    }
}

}  // namespace
}  // namespace volvis::viewer
