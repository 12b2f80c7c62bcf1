// resolve_scene(): the scene with everything it leaves to the volume filled in.
#pragma once

#include "volvis/scene/scene.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

// The default image size: square, as many pixels wide as the volume's diagonal is long in
// voxels of the smallest spacing.
int default_image_size(Vec3i dims, Vec3f spacing);

// The view of a volume in a patient's frame: the orbit of `view` (azimuth, elevation,
// roll) about the patient's axes, as a look-at, so that all zero looks from anterior
// (along posterior) with superior up and the patient's left on the image's right, as 3D
// Slicer's anterior view shows a head. Where the axes are left-handed (a mirrored file)
// that takes a mirrored image, so the view's mirror is flipped. A view with a look-at of
// its own is returned as it is, and so is every view of a volume whose axes are L, P and
// S, whose orbit already is that one.
ViewSettings anatomical_view(const ViewSettings& view, Vec3i dims, Vec3f spacing,
                             const Orientation& orientation);

// The view resolve_scene() gives `volume`: anatomical_view() for a volume in a patient's
// frame, `view` itself otherwise.
ViewSettings resolve_view(const ViewSettings& view, const Volume& volume);

// The scene with the image size, the default transfer functions and the iso value filled
// in for `volume` where `scene` leaves them unset, and for a volume in a patient's frame
// the view anatomical_view() makes. render() renders this; --dump-scene writes it.
Scene resolve_scene(const Scene& scene, const Volume& volume);
// The same for a volume known by its dimensions, spacing, value range and orientation
// (one that no process holds whole: out-of-core and distributed rendering).
Scene resolve_scene(const Scene& scene, Vec3i dims, Vec3f spacing, ValueRange range,
                    const std::optional<Orientation>& orientation);

}  // namespace volvis
