#include "volvis/viewer/axis_labels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

}  // namespace
}  // namespace volvis::viewer
