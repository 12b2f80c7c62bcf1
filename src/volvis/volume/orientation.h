// Orientation: where a volume's voxels lie in the space of its file, in DICOM's LPS
// convention (x towards the patient's left, y towards posterior, z towards superior, in
// millimetres), which ITK and MetaImage share. The readers of NIfTI (RAS) and NRRD (any of
// its anatomical spaces) convert to it, and the writers back.
//
// The voxel (i, j, k) of a volume with spacing s lies at
//     origin + axes[0] * (i * s.x) + axes[1] * (j * s.y) + axes[2] * (k * s.z).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "volvis/util/vecmath.h"

namespace volvis {

struct Orientation {
    // The position of the centre of voxel (0, 0, 0).
    Vec3d origin{0.0, 0.0, 0.0};
    // Unit vectors along the i, j and k axes: the columns of the direction matrix.
    std::array<Vec3d, 3> axes{{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
    // Whether x, y and z are the patient's left, posterior and superior. False for a
    // frame that the file names without anatomy (NRRD's scanner-xyz or 3D-right-handed):
    // the position is kept, but there is no anatomical code and no anatomical view.
    bool patient = true;
    bool operator==(const Orientation&) const = default;
};

// The anatomical code of the axes, the letter each points towards (as nibabel's
// aff2axcodes and 3D Slicer name them): "LPS" for the identity, "RAS" for i towards
// the right, j anterior, k superior. Each axis takes the patient axis it is closest to;
// two axes never take the same one.
std::string anatomical_code(const std::array<Vec3d, 3>& axes);

// The axes of a three-letter code of the letters above (any case); nullopt unless each
// patient axis appears once.
std::optional<std::array<Vec3d, 3>> axes_of_code(std::string_view code);

// The same point or direction in RAS from LPS, or in LPS from RAS: x and y negated.
inline Vec3d flip_lps_ras(Vec3d v) { return {-v.x, -v.y, v.z}; }

// Whether every axis is the positive x, y and z axis (within 1e-9): what a format that
// stores only a translation (OME-Zarr) can express.
bool axis_aligned(const Orientation& orientation);

// Whether the axes make a left-handed frame (the direction matrix's determinant is
// negative), as a mirrored file's do: FSL's MNI152 template, stored with i towards the
// patient's left in RAS, or any axis flipped alone.
bool left_handed(const std::array<Vec3d, 3>& axes);

// The volume's world directions (voxel index times spacing, the renderer's frame) of the
// patient's left, posterior and superior: the inverse of the direction matrix, by
// column. Nullopt for a singular matrix.
std::optional<std::array<Vec3d, 3>> patient_axes_in_volume(
    const std::array<Vec3d, 3>& axes);

}  // namespace volvis
