// CellRanges: per cell of a volume, a range that its reconstruction stays within, one
// plane of cells at a time.
//
// A cell is the box between eight neighbouring voxels, cell (x, y, z) having its lower
// corner at voxel (x, y, z); an axis of one voxel has one flat cell. Inside a cell both
// filters are polynomials in the position's fraction: tri-linear reconstruction of
// degree one and tri-cubic (Keys) reconstruction of degree three along each axis. Such a
// polynomial is a weighted mean of its Bernstein coefficients, with weights that are never
// negative, so it stays within their range (the convex hull property). For degree one the
// coefficients are the cell's corners. For the Keys cubic with parameter a, along one axis
// with taps v0..v3 (the corners v1 and v2), they are v1, v1 - a/3 (v2 - v0),
// v2 + a/3 (v3 - v1) and v2, from the values and the slopes -a (v2 - v0) and
// -a (v3 - v1) at the corners; in 3D the 4^3 products of those, taken axis by axis. This
// bounds the overshoot of tri-cubic reconstruction where it happens, at a step in the
// data, rather than by the most that any taps could give (0.8 times their range for
// a = -0.75).
//
// A cell whose taps include a NaN (or infinities of both signs) has the range
// [-inf, inf]. Taps are clamped into the volume as the filters clamp them.
#pragma once

#include <memory>

#include "volvis/util/vecmath.h"
#include "volvis/volume/volume.h"

namespace volvis {

// The voxels a filter reads for a sample: the corners of its cell (nearest, tri-linear) or
// those and one voxel more on every side (tri-cubic).
enum class FilterTaps { Corners, Cubic };

class CellRanges {
  public:
    // `cubic_a` is the Keys parameter, read only for FilterTaps::Cubic.
    CellRanges(const Volume& volume, FilterTaps taps, float cubic_a);
    ~CellRanges();

    // max(dims - 1, 1) per axis.
    static Vec3i cells(Vec3i dims);
    Vec3i cells() const;

    // Writes the lower and upper ends of the ranges of the cells of plane z, cells().x *
    // cells().y of each, x fastest. Asking for the planes in increasing order costs one
    // plane of voxels each: the last few planes' coefficients are kept.
    void plane(int z, float* lo, float* hi);

    // Writes the lower and upper ends of the ranges of the kBlock^3 cells from cell
    // `first` on, kBlock^3 of each, x fastest; cells beyond the volume's last take the
    // last's range. It reads only the block's taps ((kBlock + 3)^3 voxels for the
    // cubic), so a few blocks of a large volume cost far less than their planes. It
    // changes nothing, so threads may share one CellRanges for blocks.
    static constexpr int kBlock = 4;
    void block(Vec3i first, float* lo, float* hi) const;

    class Planes;  // the planes' maker, per voxel type and filter

  private:
    std::unique_ptr<Planes> planes_;
};

}  // namespace volvis
