// Shading leaves plateaus as they are: where the voxels are constant there is no surface,
// and a shaded render is the unshaded one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "volvis/render/camera.h"
#include "volvis/render/renderer.h"
#include "volvis/transfer/transfer_function_1d.h"

namespace volvis {
namespace {

// A 64^3 block of 200 in a 64 x 64 x 96 volume of zeros, filling it along x and y, with
// z in [16, 80). Seen along x, the rays through the block's middle enter and leave it
// through the faces of the volume, where the one-sided differences vanish too, so every
// sample they take lies on a plateau.
constexpr Vec3i kDims{64, 64, 96};
constexpr int kBlockBegin = 16, kBlockEnd = 80;

std::shared_ptr<const Volume> block_in_zeros() {
    auto volume = std::make_shared<Volume>(kDims, VoxelType::UInt8);
    for (int z = 0; z < kDims.z; ++z)
        for (int y = 0; y < kDims.y; ++y)
            for (int x = 0; x < kDims.x; ++x)
                volume->data<std::uint8_t>()[volume->index(x, y, z)] =
                    z >= kBlockBegin && z < kBlockEnd ? 200 : 0;
    volume->update_range();
    return volume;
}

// An orthographic view along +x, the same colour and opacity for every value: the
// unshaded image is the same wherever the rays cross the volume.
Scene view_along_x(Interpolation interpolation, bool cubic_gradient) {
    Scene scene;
    const Vec3f centre = Vec3f(kDims - Vec3i(1, 1, 1)) * 0.5f;
    scene.view.look_at = LookAt{{-5.f, centre.y, centre.z}, centre, {0, 0, 1}};
    scene.image.width = scene.image.height = 96;
    scene.sampling.interpolation = interpolation;
    scene.sampling.cubic_gradient = cubic_gradient;
    scene.transfer_function = TransferFunction1D(
        {{0.f, {0.8f, 0.6f, 0.4f, 0.05f}}, {255.f, {0.8f, 0.6f, 0.4f, 0.05f}}});
    return scene;
}

struct PlateauCase {
    Interpolation interpolation;
    bool cubic_gradient;
    ShadingModel model;
    bool packets;
};

std::string name_of(const testing::TestParamInfo<PlateauCase>& info) {
    const PlateauCase& c = info.param;
    const char* filter = c.interpolation == Interpolation::Nearest  ? "nearest"
                         : c.interpolation == Interpolation::Linear ? "linear"
                         : c.cubic_gradient                         ? "cubic_gradient"
                                                                    : "cubic";
    return std::string(filter) + (c.model == ShadingModel::Phong ? "_phong" : "_gooch") +
           (c.packets ? "_packets" : "_scalar");
}

class PlateauShading : public testing::TestWithParam<PlateauCase> {};

// The block's pixels, and those of the zeros, within 1/255 of the unshaded image in
// every channel, where the rays lie farther from the block's faces along z than the
// filter's (and its gradient's) reach: the filters' rounding leaves residues of about
// 10^-5 in gradients whose exact value is 0, which shading must not take for normals.
TEST_P(PlateauShading, EqualsTheUnshadedImage) {
    const PlateauCase& c = GetParam();
    FrameCache frames(block_in_zeros());
    Scene scene = view_along_x(c.interpolation, c.cubic_gradient);
    scene.shading.model = c.model;
    RenderOptions options;
    options.packets = c.packets;
    Scene flat = scene;
    flat.shading.model = ShadingModel::None;
    const std::vector<std::uint8_t> shaded =
        frames.render(scene, options).to_rgba8({0, 0, 0, 1});
    const std::vector<std::uint8_t> unshaded =
        frames.render(flat, options).to_rgba8({0, 0, 0, 1});
    const Scene resolved = resolve_scene(scene, frames.volume());
    const Camera camera(resolved.view, Vec3f(kDims - Vec3i(1, 1, 1)), 96, 96);
    const float reach = 3.f;  // tri-cubic gradients read two voxels either side
    int checked = 0, largest = 0;
    for (int py = 0; py < 96; ++py)
        for (int px = 0; px < 96; ++px) {
            const Vec3f at = camera.ray(float(px), float(py)).origin;
            const bool in_block =
                at.z > kBlockBegin + reach && at.z < kBlockEnd - 1 - reach;
            const bool in_zeros = at.z > 0.f && at.z < kBlockBegin - 1 - reach;
            if (at.y < 0.f || at.y > float(kDims.y - 1) || !(in_block || in_zeros))
                continue;
            const std::size_t i = 4 * (std::size_t(py) * 96 + std::size_t(px));
            for (int channel = 0; channel < 4; ++channel)
                largest =
                    std::max(largest, std::abs(int(shaded[i + std::size_t(channel)]) -
                                               int(unshaded[i + std::size_t(channel)])));
            ++checked;
        }
    EXPECT_LE(largest, 1);
    EXPECT_GT(checked, 2000);
}

std::vector<PlateauCase> plateau_cases() {
    std::vector<PlateauCase> cases;
    for (bool packets : {true, false})
        for (ShadingModel model : {ShadingModel::Phong, ShadingModel::Gooch}) {
            cases.push_back({Interpolation::Nearest, false, model, packets});
            cases.push_back({Interpolation::Linear, false, model, packets});
            cases.push_back({Interpolation::Cubic, false, model, packets});
            cases.push_back({Interpolation::Cubic, true, model, packets});
        }
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Filters, PlateauShading, testing::ValuesIn(plateau_cases()),
                         name_of);

}  // namespace
}  // namespace volvis
