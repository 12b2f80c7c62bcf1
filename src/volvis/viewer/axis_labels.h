// The labels of the 3D view's orientation axes. Without patient orientation each axis is
// named by its letter in the volume's frame (x, y, z); with it, by the anatomical letter
// its positive direction points towards (L or R, P or A, S or I), as 3D Slicer labels its
// orientation marker, so that the marker tells which side of the patient faces the viewer.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "volvis/volume/orientation.h"

namespace volvis::viewer {

// The label of the positive x, y and z axis of the volume's frame (voxel index times
// spacing). An oblique axis takes the letter of the patient axis it is closest to, as
// anatomical_code() names it (and `volvis info` prints), so that the three differ.
std::array<std::string, 3> orientation_axis_labels(
    const std::optional<Orientation>& orientation);

}  // namespace volvis::viewer
