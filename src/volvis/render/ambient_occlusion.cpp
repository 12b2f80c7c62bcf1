#include "volvis/render/ambient_occlusion.h"

#include <algorithm>
#include <cmath>

namespace volvis {

namespace {

// Sums of `in` over the 2 r + 1 nodes about each node along `axis`, nodes outside 0.
NodeGrid box_sums(const NodeGrid& in, int axis, int r) {
    NodeGrid out(in.nodes, in.stride);
    const int n = in.nodes[axis];
    for (int k = 0; k < in.nodes.z; ++k)
        for (int j = 0; j < in.nodes.y; ++j)
            for (int i = 0; i < in.nodes.x; ++i) {
                Vec3i at{i, j, k};
                const int centre = at[axis];
                float sum = 0.f;
                for (int c = std::max(centre - r, 0); c <= std::min(centre + r, n - 1);
                     ++c) {
                    at[axis] = c;
                    sum += in.at(at.x, at.y, at.z);
                }
                out.at(i, j, k) = sum;
            }
    return out;
}

}  // namespace

NodeGrid ambient_occlusion(const NodeGrid& depths, float radius) {
    NodeGrid opacity(depths.nodes, depths.stride);
    for (std::size_t n = 0; n < depths.values.size(); ++n)
        opacity.values[n] = -std::expm1(-depths.values[n]);
    const int r = std::max(1, int(std::lround(radius / float(depths.stride))));
    NodeGrid sums = box_sums(box_sums(box_sums(opacity, 0, r), 1, r), 2, r);
    const float cube = float((2 * r + 1) * (2 * r + 1) * (2 * r + 1));
    for (float& v : sums.values) v = std::clamp(2.f * v / cube - 1.f, 0.f, 1.f);
    return sums;
}

}  // namespace volvis
