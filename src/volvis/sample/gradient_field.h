// Gradients by central differences, computed once per volume and interpolated
// tri-linearly at sample points.
#pragma once

#include <vector>

#include "volvis/util/simd.h"
#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

class GradientField {
  public:
    GradientField() = default;
    // Central differences (v[i+1] - v[i-1]) / 2 inside, one-sided differences at the
    // border, divided by the spacing so the gradient is in data units per world unit.
    explicit GradientField(const Volume& volume);

    Vec3i dims() const { return dims_; }
    Vec3f at(int x, int y, int z) const {
        return gradients_[std::size_t(x) +
                          std::size_t(dims_.x) *
                              (std::size_t(y) + std::size_t(dims_.y) * z)];
    }
    // The largest gradient magnitude over all voxels (what boundary enhancement and the
    // 2D transfer function normalise by); 0 for a constant volume.
    float max_magnitude() const { return max_magnitude_; }

    // Tri-linear interpolation of the voxel gradients at index-space position p (clamped
    // to the volume, as the scalar filters are).
    Vec3f interpolate(Vec3f p) const;
    // The same at kLanes positions: lane i of the result at (x[i], y[i], z[i]) where
    // `active` is set, 0 elsewhere. Computed from `voxels` (the volume this field was
    // made from) where the cell's differences are all central, read from the field
    // elsewhere. The field is 12 bytes per voxel and no cache holds it; the 4^3 voxels
    // around a sample are mostly in the lines its own reconstruction has just read. T is
    // the voxel type, Offsets the lanes' voxel offsets (see filters.h).
    template <simd::LaneOffsets Offsets = simd::Int, typename T>
    simd::Vec3 interpolate(const T* voxels, simd::Float x, simd::Float y, simd::Float z,
                           simd::Mask active) const;

  private:
    // The cell of p (clamped to the volume, its upper corner always inside) and the
    // fractions of p within it, along one axis.
    template <typename F, typename I>
    F split(F p, int axis, I& cell) const;
    // The interpolation within the cell whose lower corner is voxel `corner`, as four
    // floats (x, y, z, and one to ignore): each voxel's gradient is one 16-byte load.
    simd::Float4 interpolate_cell(std::ptrdiff_t corner, float fx, float fy,
                                  float fz) const;

    Vec3i dims_{0, 0, 0};
    Vec3f inv_spacing_{1.f, 1.f, 1.f};
    std::ptrdiff_t
        step_[3]{};  // from a voxel to its neighbour along each axis (0 if none)
    // One gradient per voxel, and a zero one after the last so that the 16-byte load of
    // the last voxel stays inside.
    LargeArray<Vec3f> gradients_;
    float max_magnitude_ = 0.f;
};

}  // namespace volvis
