// The k-d split of a volume into bricks, one per process of a distributed render, and
// the order in which the view sees them.
//
// The volume's box (voxel centres 0 .. dims - 1) is cut recursively at voxel planes
// along its longest axis; the two sides of a cut share the voxel plane of the cut, which
// the tri-linear cells on both sides need. The tree has a shape that binary-swap
// compositing can walk: P, the largest power of two not above the brick count N, groups
// of one or two bricks form a perfect binary tree (the N - P first groups hold two), and
// every cut divides the cells of its box in proportion to the bricks on either side, so
// that the bricks hold about as many voxels each. Bricks are numbered in the tree's
// order, low side first, and brick i is the part of rank i.
#pragma once

#include <vector>

#include "volvis/render/camera.h"
#include "volvis/util/vecmath.h"

namespace volvis::distributed {

// Voxels lo .. hi along each axis, both included.
struct VoxelBox {
    Vec3i lo{0, 0, 0}, hi{0, 0, 0};
    Vec3i dims() const { return hi - lo + Vec3i(1, 1, 1); }
    bool operator==(const VoxelBox&) const = default;
};

// A cut of the tree: the bricks first .. middle - 1 lie on its low side (coordinates up
// to `plane` along `axis`), middle .. end - 1 on its high side.
struct KdCut {
    int axis = 0;
    int plane = 0;
    int first = 0, middle = 0, end = 0;
};

class KdSplit {
  public:
    // Splits a volume of `dims` voxels into `count` bricks. Throws Error if it has fewer
    // cells along its longest axes than a cut needs (every brick at least one cell wide
    // along each axis it is cut along).
    KdSplit(Vec3i dims, int count);

    Vec3i dims() const { return dims_; }
    int count() const { return int(bricks_.size()); }
    // Brick i: the voxels it renders, the faces it shares with its neighbours included.
    const VoxelBox& brick(int i) const { return bricks_[std::size_t(i)]; }
    // Brick i grown by `ghost` voxels on every side but at the volume's border: what its
    // process reads, so that filters, gradients and isosurface overlaps near its faces
    // see the voxels beyond them.
    VoxelBox with_ghosts(int i, int ghost) const;
    const std::vector<KdCut>& cuts() const { return cuts_; }

    // The binary-swap groups: P of them, group g holding bricks first_brick(g) and, for
    // g < count() - P, first_brick(g) + 1.
    int groups() const { return groups_; }
    int first_brick(int group) const;
    int group_of(int brick) const;

    // The cut that separates bricks a and b (a != b): the one nearest the leaves whose
    // sides hold one each.
    const KdCut& cut_between(int a, int b) const;

  private:
    void split(VoxelBox box, int first_group, int group_end);
    void split_bricks(VoxelBox box, int first, int end);

    Vec3i dims_;
    int groups_ = 1;
    std::vector<VoxelBox> bricks_;
    std::vector<KdCut> cuts_;
};

// Which side of each cut the view sees first: for an orthographic view, the side its
// rays leave, along the cut's axis, before they reach the other; for a perspective one,
// the eye's side. Rays run parallel to a cut they never cross, and either side will do.
class VisibilityOrder {
  public:
    // `camera` frames the whole volume; `spacing` is its voxel spacing.
    VisibilityOrder(const Camera& camera, Vec3f spacing);
    // Whether the low side of `cut` lies in front of the high side.
    bool low_in_front(const KdCut& cut) const;
    // Whether brick a lies in front of brick b.
    bool in_front(const KdSplit& split, int a, int b) const;
    // The bricks front to back.
    std::vector<int> front_to_back(const KdSplit& split) const;

  private:
    bool perspective_;
    Vec3f eye_;        // index space
    Vec3f direction_;  // index space, orthographic views
};

}  // namespace volvis::distributed
