// A synthetic CT-like head for benchmarks: air around a body of soft tissue, a skull of
// bone-like density, brain with darker ventricles and a few dense inclusions, with a
// little deterministic noise everywhere (real CT air is not exactly zero either). It is
// a stand-in for a scan of a given size, not a model of anatomy.
#pragma once

#include "volvis/volume/volume.h"

namespace volvis {

// The CT-like field over p in [-1, 1]^3, in [0, 1] (air about 0, soft tissue about 0.35,
// bone 0.8 to 1), without the noise.
float ct_like(Vec3f p);

// Samples ct_like on an n^3 grid and adds noise from a hash of the voxel index, so the
// volume is the same on every machine. Up to n = 256 the voxels are uint8 (0..255);
// larger volumes are uint16 with 12 bits used (0..4095), as CT scanners write them.
Volume make_ct_like(int n = 256);
// The same with uint16 voxels (12 bits used) if `wide`, else uint8, whatever the size.
// `body_noise` adds white noise of that amplitude (a fraction of full scale, uniform in
// +-body_noise) inside the body, weighted by the field's density up to soft tissue so
// that the air stays as it is: with 0.25 every brick inside the body spans most of the
// transfer function, the case that defeats skipping by brick ranges.
Volume make_ct_like(int n, bool wide, float body_noise = 0.f);

}  // namespace volvis
