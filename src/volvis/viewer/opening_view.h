// The view the viewer opens a volume with: of the four sides the orbit looks from at
// elevation 0 (azimuth 0, 90, 180, 270), the one from which the opening transfer function
// leaves the volume's centre least hidden.
//
// A scan is centred on its object, and what holds the object (a support, a holder, the
// bottom of a container) lies to one side of it, often with the object's own values, so
// that no function of the value alone makes it clear (walnut's holder, a slab of the
// kernel's and shell's values across the whole field, lies between the default view and
// the nut). From the side the holder is on, rays pass through it before they reach the
// object; from the other sides it lies beside or behind the object. So each side is
// scored by the transmittance rays keep from the volume's face to its middle, averaged
// over the face, and the best side opens the volume. The viewer's usual view (azimuth 0,
// looking along +y) stays unless another side lets kOpeningViewGain more of the light
// through, so that volumes seen about as well from every side (the nucleon, the
// Christmas tree, the CT head) open as everywhere else in VolVis.
//
// A volume with patient orientation keeps the anatomical view (from anterior, superior
// up), which is what a reader of medical images expects, whatever lies in front.
#pragma once

#include "volvis/scene/scene.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/volume.h"

namespace volvis::viewer {

inline constexpr float kOpeningViewGain = 0.1f;

// The mean, over the rays from the side at `azimuth` (0, 90, 180 or 270: looking along
// +y, +x, -y or -x), of the transmittance of `transfer_function` from the volume's face to
// its middle, voxel by voxel, with the renderer's lookup table of the function (the
// opacity corrected for the spacing along the ray, as for the renderer's steps). 1 where
// nothing lies in front of the middle.
float transmittance_to_centre(const Volume& volume,
                              const TransferFunction1D& transfer_function, int azimuth);

// The default view (ViewSettings{}) turned to the best side, as above.
ViewSettings opening_view(const Volume& volume,
                          const TransferFunction1D& transfer_function);

}  // namespace volvis::viewer
