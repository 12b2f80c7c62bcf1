// Gradients by central differences, interpolated tri-linearly at sample points and
// computed from the voxels where they are read.
//
// Nothing per voxel is stored: a field of float gradients would take 12 bytes a voxel,
// six times a 16-bit volume itself (1.5 GiB for 512^3, 96 GiB for 2048^3). Packets
// compute their gradients for all lanes at once in the cells whose differences are all
// central, where most samples lie: the 4^3 voxels they read are mostly in the cache lines
// that the sample's own reconstruction has just read, where a field's 96 bytes per cell
// are not. The cells at the border and the paths that sample one ray at a time compute
// theirs from the voxels too, for more arithmetic per sample than reading a field and no
// memory (see docs/performance.md), with the same differences, scaled and interpolated
// as a field's would be.
#pragma once

#include <cstddef>

#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

class GradientField {
  public:
    GradientField() = default;
    // Central differences (v[i+1] - v[i-1]) / 2 inside, one-sided differences at the
    // border, divided by the spacing so the gradient is in data units per world unit.
    // The field reads `volume`, which must outlive it; constructing it takes one pass
    // over the voxels, for max_magnitude().
    explicit GradientField(const Volume& volume);

    Vec3i dims() const { return dims_; }
    // The gradient at voxel (x, y, z).
    Vec3f at(int x, int y, int z) const;
    // The largest gradient magnitude over all voxels (what boundary enhancement and the
    // 2D transfer function normalise by); 0 for a constant volume.
    float max_magnitude() const { return max_magnitude_; }
    // The bytes the field occupies: the object itself, whatever the volume's size.
    std::size_t bytes() const { return sizeof(*this); }

    // Tri-linear interpolation of the voxel gradients at index-space position p (clamped
    // to the volume, as the scalar filters are).
    Vec3f interpolate(Vec3f p) const;
    // The same at kLanes positions: lane i of the result at (x[i], y[i], z[i]) where
    // `active` is set, 0 elsewhere. `voxels` are those of the volume this field was made
    // from; where the cell's differences are all central they are read for all lanes at
    // once, elsewhere lane by lane as interpolate(Vec3f) reads them. T is the voxel
    // type, Offsets the lanes' voxel offsets (see filters.h).
    template <simd::LaneOffsets Offsets = simd::Int, typename T>
    simd::Vec3 interpolate(const T* voxels, simd::Float x, simd::Float y, simd::Float z,
                           simd::Mask active) const;

  private:
    // The cell of p (clamped to the volume, its upper corner always inside) and the
    // fractions of p within it, along one axis.
    template <typename F, typename I>
    F split(F p, int axis, I& cell) const;
    // The largest squared gradient magnitude over the voxels of row (y, z) of v.
    template <typename T>
    float row_max_squared(const T* v, int y, int z) const;
    // The gradient at voxel (x, y, z) of the voxels v, as four floats (x, y, z, 0).
    template <typename T>
    simd::Float4 voxel_gradient(const T* v, int x, int y, int z) const;
    // interpolate(Vec3f) for the voxel type T.
    template <typename T>
    Vec3f interpolate(const T* v, Vec3f p) const;

    const Volume* volume_ = nullptr;
    Vec3i dims_{0, 0, 0};
    Vec3f inv_spacing_{1.f, 1.f, 1.f};
    std::ptrdiff_t
        step_[3]{};  // from a voxel to its neighbour along each axis (0 if none)
    float max_magnitude_ = 0.f;
};

}  // namespace volvis
