// Linear rescaling of stored voxel values (value * slope + intercept), as DICOM and NIfTI
// ask for, and the choice of a voxel type that holds the rescaled values.
#pragma once

#include <cstddef>
#include <span>

#include "volvis/volume/volume.h"

namespace volvis::io {

struct Rescale {
    double slope = 1.0;
    double intercept = 0.0;

    bool identity() const { return slope == 1.0 && intercept == 0.0; }
    // Integer slope and intercept, so that integer stored values stay integers.
    bool integral() const;
    double operator()(double value) const { return value * slope + intercept; }
};

// Int16 if `integral` and [min, max] fits in it, else Float32: CT in Hounsfield units
// stays 16-bit, fractional values become float.
VoxelType rescaled_type(double min, double max, bool integral);

// Writes rescale(in[i]) to voxel first + i of `out`, converted to out's voxel type.
template <typename T>
void copy_rescaled(std::span<const T> in, Rescale rescale, Volume& out,
                   std::size_t first) {
    visit_voxel_type(out.type(), [&](auto zero) {
        using Out = decltype(zero);
        Out* dst = out.data<Out>() + first;
        for (std::size_t i = 0; i < in.size(); ++i) dst[i] = Out(rescale(double(in[i])));
    });
}

}  // namespace volvis::io
