// Built-in volumes with analytic definitions, usable wherever a file name is accepted as
// "builtin:NAME[:N]". Each function evaluates the continuous field, and each make_
// function samples it at voxel centres.
#pragma once

#include <optional>
#include <string_view>

#include "volvis/volume/volume.h"

namespace volvis {

// The Marschner–Lobb test signal (Marschner & Lobb 1994) with fM = 6 and alpha = 0.25,
// over p in [-1, 1]^3; values lie in [0, 1].
float marschner_lobb(Vec3f p);
// Its gradient, by differentiating the formula (0 along x and y on the z axis, where the
// radial term is flat).
Vec3f marschner_lobb_gradient(Vec3f p);
// Samples marschner_lobb on an n^3 grid whose corner voxels sit at -1 and +1 (float32).
Volume make_marschner_lobb(int n = 41);

// A radial distance field: each voxel holds its Euclidean distance, in voxels, from the
// grid centre ((n-1)/2 on every axis), so the isosurface at value r is the sphere of
// radius r.
Volume make_sphere(int n = 64);

// The 3D Shepp–Logan head phantom (Kak & Slaney, Principles of Computerized Tomographic
// Imaging, 1988, table 3.3), the sum of ten ellipsoid densities over p in [-1, 1]^3.
float shepp_logan(Vec3f p);
Volume make_shepp_logan(int n = 128);

// The body noise of builtin:ct-like-noisy (see make_ct_like).
inline constexpr float kCtLikeBodyNoise = 0.25f;

// Returns the volume named by "builtin:NAME[:N]" (NAME: marschner-lobb, sphere,
// shepp-logan, or ct-like and ct-like-noisy from ct_phantom.h), std::nullopt if `spec`
// does not start with "builtin:", and throws Error for an unknown name or a bad N.
std::optional<Volume> make_builtin(std::string_view spec);

}  // namespace volvis
