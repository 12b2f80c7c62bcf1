#include "volvis/volume/orientation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace volvis {
namespace {

using Axes = std::array<Vec3d, 3>;

TEST(AnatomicalCode, NamesTheSideEachAxisPointsTowards) {
    EXPECT_EQ(anatomical_code({{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}), "LPS");
    // nibabel's aff2axcodes(numpy.eye(4)) is RAS: NIfTI's identity, in LPS.
    EXPECT_EQ(anatomical_code({{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}}), "RAS");
    // A coronal DICOM series: rows to the left, columns down, slices to posterior.
    EXPECT_EQ(anatomical_code({{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}}), "LIP");
    // Sagittal: i anterior, j inferior, k to the left.
    EXPECT_EQ(anatomical_code({{{0, -1, 0}, {0, 0, -1}, {1, 0, 0}}}), "AIL");
}

TEST(AnatomicalCode, TakesTheClosestAxisOfATiltedVolume) {
    const double a = 20.0 * std::numbers::pi / 180.0;  // about x
    Axes tilted{
        {{1, 0, 0}, {0, std::cos(a), std::sin(a)}, {0, -std::sin(a), std::cos(a)}}};
    EXPECT_EQ(anatomical_code(tilted), "LPS");
}

TEST(AnatomicalCode, NeverGivesTwoAxesOneLetter) {
    // j lies 45 degrees between P and S, slightly nearer S than k does: k, along S, takes
    // S first, and j takes P.
    const double h = std::sqrt(0.5);
    Axes axes{{{1, 0, 0}, {0, h - 1e-3, h + 1e-3}, {0, 0, 1}}};
    EXPECT_EQ(anatomical_code(axes), "LPS");
}

TEST(AxesOfCode, InvertsTheCode) {
    for (const char* code : {"LPS", "RAS", "LIP", "AIL", "ras", "SRA"}) {
        std::optional<Axes> axes = axes_of_code(code);
        ASSERT_TRUE(axes) << code;
        std::string upper = code;
        for (char& c : upper) c = char(std::toupper(static_cast<unsigned char>(c)));
        EXPECT_EQ(anatomical_code(*axes), upper);
    }
    EXPECT_FALSE(axes_of_code("LLS"));  // L twice
    EXPECT_FALSE(axes_of_code("RLS"));  // one axis twice
    EXPECT_FALSE(axes_of_code("???"));
    EXPECT_FALSE(axes_of_code("LP"));
}

TEST(AxisAligned, OnlyForTheIdentity) {
    Orientation o;
    o.origin = {5, -3, 2};
    EXPECT_TRUE(axis_aligned(o));
    o.axes[0] = {-1, 0, 0};
    EXPECT_FALSE(axis_aligned(o));
}

TEST(LeftHanded, ForMirroredCodesOnly) {
    // Every code's handedness: LPS and RAS are rotations of each other (about S), LAS
    // (FSL's MNI152) and LPI flip one axis of LPS, and PIL one of PIR.
    for (const char* code : {"LPS", "RAS", "LAI", "LIP", "PIR", "SAL"})
        EXPECT_FALSE(left_handed(*axes_of_code(code))) << code;
    for (const char* code : {"LAS", "RPS", "LPI", "PIL", "RAI"})
        EXPECT_TRUE(left_handed(*axes_of_code(code))) << code;
    // Oblique: a rotation stays right-handed, and the same rotation of a flipped frame
    // left-handed.
    const double a = 0.4, c = std::cos(a), s = std::sin(a);
    EXPECT_FALSE(left_handed({{{c, s, 0}, {-s, c, 0}, {0, 0, 1}}}));
    EXPECT_TRUE(left_handed({{{c, s, 0}, {-s, c, 0}, {0, 0, -1}}}));
}

TEST(PatientAxesInVolume, IsTheInverseOfTheDirections) {
    const double a = 0.3;
    Axes axes{
        {{std::cos(a), std::sin(a), 0}, {0, 0, -1}, {-std::sin(a), std::cos(a), 0}}};
    std::optional<Axes> inverse = patient_axes_in_volume(axes);
    ASSERT_TRUE(inverse);
    // Each patient axis, mapped back through the directions, is itself.
    for (int p = 0; p < 3; ++p) {
        Vec3d back = axes[0] * (*inverse)[p].x + axes[1] * (*inverse)[p].y +
                     axes[2] * (*inverse)[p].z;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], p == c ? 1.0 : 0.0, 1e-12);
    }
    EXPECT_FALSE(patient_axes_in_volume({{{1, 0, 0}, {1, 0, 0}, {0, 0, 1}}}));
}

}  // namespace
}  // namespace volvis
