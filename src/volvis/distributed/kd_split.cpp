#include "volvis/distributed/kd_split.h"

#include <algorithm>
#include <cmath>

#include "volvis/util/error.h"

namespace volvis::distributed {

KdSplit::KdSplit(Vec3i dims, int count) : dims_(dims) {
    if (count < 1) throw Error("distributed rendering", "needs at least one process");
    while (groups_ * 2 <= count) groups_ *= 2;
    bricks_.resize(std::size_t(count));
    split({{0, 0, 0}, dims - Vec3i(1, 1, 1)}, 0, groups_);
}

int KdSplit::first_brick(int group) const {
    return group + std::min(group, count() - groups_);
}

int KdSplit::group_of(int brick) const {
    const int pairs = count() - groups_;
    return brick < 2 * pairs ? brick / 2 : brick - pairs;
}

VoxelBox KdSplit::with_ghosts(int i, int ghost) const {
    const VoxelBox& b = brick(i);
    return {max(b.lo - Vec3i(ghost, ghost, ghost), Vec3i(0, 0, 0)),
            min(b.hi + Vec3i(ghost, ghost, ghost), dims_ - Vec3i(1, 1, 1))};
}

const KdCut& KdSplit::cut_between(int a, int b) const {
    for (const KdCut& cut : cuts_)
        if (std::min(a, b) >= cut.first && std::max(a, b) < cut.end &&
            (a < cut.middle) != (b < cut.middle))
            return cut;
    throw Error("distributed rendering",
                str_cat("no cut between bricks ", a, " and ", b));
}

namespace {

// The cut of `box` whose low side gets `low` of its `total` bricks: across its longest
// axis in cells (z before y before x where they tie, so that bricks are runs of whole
// rows and planes of the file where they can be), at the voxel plane that divides the
// cells in that proportion, each side keeping one cell at least.
KdCut make_cut(const VoxelBox& box, int low, int total, Vec3i dims) {
    const Vec3i cells = box.hi - box.lo;
    int axis = 2;
    for (int a : {1, 0})
        if (cells[a] > cells[axis]) axis = a;
    if (cells[axis] < 2)
        throw Error("distributed rendering",
                    str_cat("a volume of ", dims.x, "x", dims.y, "x", dims.z,
                            " voxels is too small to split into this many bricks"));
    int plane = box.lo[axis] + int(std::lround(double(cells[axis]) * low / total));
    plane = std::clamp(plane, box.lo[axis] + 1, box.hi[axis] - 1);
    return {axis, plane, 0, 0, 0};
}

}  // namespace

void KdSplit::split(VoxelBox box, int first_group, int group_end) {
    if (group_end - first_group == 1) {
        split_bricks(box, first_brick(first_group), first_brick(group_end));
        return;
    }
    const int middle_group = (first_group + group_end) / 2;
    const int first = first_brick(first_group), middle = first_brick(middle_group),
              end = first_brick(group_end);
    KdCut cut = make_cut(box, middle - first, end - first, dims_);
    cut.first = first, cut.middle = middle, cut.end = end;
    cuts_.push_back(cut);
    VoxelBox low = box, high = box;
    low.hi[cut.axis] = high.lo[cut.axis] = cut.plane;
    split(low, first_group, middle_group);
    split(high, middle_group, group_end);
}

void KdSplit::split_bricks(VoxelBox box, int first, int end) {
    if (end - first == 1) {
        bricks_[std::size_t(first)] = box;
        return;
    }
    KdCut cut = make_cut(box, 1, 2, dims_);
    cut.first = first, cut.middle = first + 1, cut.end = end;
    cuts_.push_back(cut);
    VoxelBox low = box, high = box;
    low.hi[cut.axis] = high.lo[cut.axis] = cut.plane;
    bricks_[std::size_t(first)] = low;
    bricks_[std::size_t(first) + 1] = high;
}

VisibilityOrder::VisibilityOrder(const Camera& camera, Vec3f spacing)
    : perspective_(camera.projection() == Projection::Perspective),
      eye_(camera.eye() / spacing),
      direction_(camera.forward() / spacing) {}

bool VisibilityOrder::low_in_front(const KdCut& cut) const {
    if (perspective_) return eye_[cut.axis] <= float(cut.plane);
    return direction_[cut.axis] >= 0.f;
}

bool VisibilityOrder::in_front(const KdSplit& split, int a, int b) const {
    const KdCut& cut = split.cut_between(a, b);
    return (a < cut.middle) == low_in_front(cut);
}

std::vector<int> VisibilityOrder::front_to_back(const KdSplit& split) const {
    std::vector<int> order(std::size_t(split.count()));
    for (int i = 0; i < split.count(); ++i) order[std::size_t(i)] = i;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return a != b && in_front(split, a, b); });
    return order;
}

}  // namespace volvis::distributed
