#include "volvis/distributed/part.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace volvis::distributed {

int ghost_voxels(const Scene& scene) {
    int ghost = 2;
    if (scene.mode == RenderMode::Isosurface)
        ghost += int(std::ceil(1.5f * std::max(scene.sampling.step, 0.f)));
    // A pre-integrated segment entering through a shared face starts a step before it.
    if (preintegrates(scene)) ghost += int(std::ceil(std::max(scene.sampling.step, 0.f)));
    return ghost;
}

Volume cut_part(const Volume& whole, const VoxelBox& box) {
    Volume part(box.dims(), whole.type(), whole.spacing());
    const std::size_t size = voxel_size(whole.type());
    const std::size_t row = std::size_t(box.dims().x) * size;
    std::byte* out = part.bytes().data();
    for (int z = box.lo.z; z <= box.hi.z; ++z)
        for (int y = box.lo.y; y <= box.hi.y; ++y, out += row)
            std::memcpy(out, whole.bytes().data() + whole.index(box.lo.x, y, z) * size,
                        row);
    part.update_range();
    return part;
}

ValueRange finite_range(const Volume& part) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    if (part.type() != VoxelType::Float32) return part.range();
    const float* v = part.data<float>();
    for (std::size_t i = 0, n = part.voxel_count(); i < n; ++i)
        if (std::isfinite(v[i])) return part.range();
    return {kInf, -kInf};
}

ValueRange whole_range(ValueRange combined) {
    if (combined.min > combined.max) return {0.f, 0.f};
    return combined;
}

void make_part_finite(Volume& part, ValueRange whole) {
    if (part.type() != VoxelType::Float32) return;
    float* v = part.data<float>();
    for (std::size_t i = 0, n = part.voxel_count(); i < n; ++i)
        if (!std::isfinite(v[i])) v[i] = v[i] > 0.f ? whole.max : whole.min;
    part.update_range();
}

float brick_max_gradient(const GradientField& gradients, const VoxelBox& brick,
                         Vec3i offset) {
    float max_squared = 0.f;
    for (int z = brick.lo.z; z <= brick.hi.z; ++z)
        for (int y = brick.lo.y; y <= brick.hi.y; ++y)
            for (int x = brick.lo.x; x <= brick.hi.x; ++x) {
                const Vec3f g = gradients.at(x - offset.x, y - offset.y, z - offset.z);
                max_squared = std::max(max_squared, dot(g, g));
            }
    return std::sqrt(max_squared);
}

RenderOptions part_options(RenderOptions options, RenderMode mode, const VoxelBox& brick,
                           const VoxelBox& part_box, Vec3i whole_dims, ValueRange range,
                           float max_gradient) {
    options.brick = IndexBox{Vec3f(brick.lo), Vec3f(brick.hi)};
    options.part = VolumePart{part_box.lo, whole_dims, range, max_gradient};
    const CompositeOp op = composite_op(mode);
    options.depth = op != CompositeOp::Over;
    options.mip_values = op == CompositeOp::Maximum;
    return options;
}

}  // namespace volvis::distributed
