// The MPI-free parts of distributed rendering: the k-d split, the visibility order, the
// compositing operators and the binary-swap schedule, and parts rendered in one process
// and composited, which must give the one-process image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>

#include "volvis/distributed/compositing.h"
#include "volvis/distributed/kd_split.h"
#include "volvis/distributed/part.h"
#include "volvis/render/renderer.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/util/error.h"
#include "volvis/volume/ct_phantom.h"
#include "volvis/volume/phantoms.h"

namespace volvis::distributed {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

bool contains(const VoxelBox& b, Vec3i p) {
    for (int a = 0; a < 3; ++a)
        if (p[a] < b.lo[a] || p[a] > b.hi[a]) return false;
    return true;
}

TEST(KdSplit, BricksCoverTheVolumeSharingOnlyTheirFaces) {
    for (Vec3i dims : {Vec3i(41, 41, 41), Vec3i(64, 20, 33), Vec3i(9, 30, 7)})
        for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 13, 16}) {
            SCOPED_TRACE(testing::Message()
                         << dims.x << "x" << dims.y << "x" << dims.z << " in " << n);
            KdSplit split(dims, n);
            ASSERT_EQ(split.count(), n);
            // Every cell (the cube of voxels p .. p + 1) lies in exactly one brick.
            std::size_t cells = 0, largest = 0, smallest = SIZE_MAX;
            for (int i = 0; i < n; ++i) {
                Vec3i c = split.brick(i).hi - split.brick(i).lo;
                ASSERT_GE(std::min({c.x, c.y, c.z}), 1);
                std::size_t count = std::size_t(c.x) * c.y * c.z;
                cells += count, largest = std::max(largest, count);
                smallest = std::min(smallest, count);
            }
            EXPECT_EQ(cells, std::size_t(dims.x - 1) * (dims.y - 1) * (dims.z - 1));
            for (int z = 0; z + 1 < dims.z; z += 3)
                for (int y = 0; y + 1 < dims.y; y += 2)
                    for (int x = 0; x + 1 < dims.x; ++x) {
                        int owners = 0;
                        for (int i = 0; i < n; ++i)
                            owners += contains(split.brick(i), {x, y, z}) &&
                                      contains(split.brick(i), {x + 1, y + 1, z + 1});
                        ASSERT_EQ(owners, 1) << x << "," << y << "," << z;
                    }
            // Within a factor of two of one another, where the volume is large enough.
            if (dims.x >= 41) {
                EXPECT_LE(largest, 2 * smallest);
            }
            // Ghosts grow a brick but never beyond the volume.
            for (int i = 0; i < n; ++i) {
                VoxelBox g = split.with_ghosts(i, 3);
                EXPECT_TRUE(contains(g, split.brick(i).lo) &&
                            contains(g, split.brick(i).hi));
                EXPECT_TRUE(contains({{0, 0, 0}, dims - Vec3i(1, 1, 1)}, g.lo));
                EXPECT_TRUE(contains({{0, 0, 0}, dims - Vec3i(1, 1, 1)}, g.hi));
            }
        }
}

TEST(KdSplit, GroupsPairTheBricksBeyondAPowerOfTwo) {
    KdSplit split({64, 64, 64}, 6);  // 4 groups: {0, 1}, {2, 3}, {4}, {5}
    EXPECT_EQ(split.groups(), 4);
    EXPECT_EQ(split.first_brick(0), 0);
    EXPECT_EQ(split.first_brick(1), 2);
    EXPECT_EQ(split.first_brick(2), 4);
    EXPECT_EQ(split.first_brick(3), 5);
    EXPECT_EQ(split.first_brick(4), 6);
    for (int b = 0; b < 6; ++b)
        EXPECT_EQ(split.group_of(b),
                  std::vector<int>({0, 0, 1, 1, 2, 3})[std::size_t(b)]);
    // The cut between the bricks of a group is the last one above them.
    EXPECT_EQ(split.cut_between(0, 1).first, 0);
    EXPECT_EQ(split.cut_between(0, 1).end, 2);
    EXPECT_EQ(split.cut_between(1, 5).first, 0);
    EXPECT_EQ(split.cut_between(1, 5).middle, 4);
}

TEST(KdSplit, RefusesAVolumeTooSmallForTheBricks) {
    EXPECT_THROW(KdSplit({3, 3, 3}, 9), Error);
    EXPECT_NO_THROW(KdSplit({3, 3, 3}, 8));  // one cell each
    EXPECT_NO_THROW(KdSplit({3, 3, 3}, 1));
}

// The front-to-back order of the bricks along a ray through them is the order in which
// the ray meets them.
TEST(VisibilityOrder, IsTheOrderInWhichRaysMeetTheBricks) {
    const Vec3i dims{50, 40, 45};
    KdSplit split(dims, 7);
    for (Projection projection : {Projection::Orthographic, Projection::Perspective})
        for (float azimuth : {0.f, 30.f, 135.f, 250.f})
            for (float elevation : {-60.f, 0.f, 20.f, 89.f}) {
                ViewSettings view;
                view.projection = projection;
                view.azimuth = azimuth, view.elevation = elevation;
                Camera camera(view, Vec3f(dims - Vec3i(1, 1, 1)), 32, 32);
                VisibilityOrder order(camera, {1, 1, 1});
                std::vector<int> front_to_back = order.front_to_back(split);
                std::vector<int> rank(std::size_t(split.count()));
                for (std::size_t i = 0; i < front_to_back.size(); ++i)
                    rank[std::size_t(front_to_back[i])] = int(i);
                for (int py = 0; py < 32; py += 3)
                    for (int px = 0; px < 32; px += 3) {
                        Ray ray = camera.ray(float(px), float(py));
                        int last = -1;
                        for (float t = 0.f; t < 400.f; t += 0.25f) {
                            Vec3f p = ray.origin + ray.direction * t;
                            for (int i = 0; i < split.count(); ++i) {
                                const VoxelBox& b = split.brick(i);
                                bool inside = true;
                                // Strictly inside: on a face both bricks hold the point.
                                for (int a = 0; a < 3; ++a)
                                    inside &=
                                        p[a] > float(b.lo[a]) && p[a] < float(b.hi[a]);
                                if (!inside) continue;
                                ASSERT_GE(rank[std::size_t(i)], last)
                                    << "azimuth " << azimuth << " elevation "
                                    << elevation;
                                last = rank[std::size_t(i)];
                            }
                        }
                    }
            }
}

std::vector<float> random_fragments(CompositeOp op, std::size_t pixels,
                                    std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<float> f(pixels * std::size_t(channels(op)));
    for (std::size_t p = 0; p < pixels; ++p) {
        float* x = &f[p * std::size_t(channels(op))];
        const float a = u(rng) < 0.2f ? 0.f : u(rng);
        if (op == CompositeOp::Over) {
            x[0] = a * u(rng), x[1] = a * u(rng), x[2] = a * u(rng), x[3] = a;
        } else if (op == CompositeOp::Nearest) {
            x[0] = u(rng), x[1] = u(rng), x[2] = u(rng), x[3] = 1.f;
            x[4] = a == 0.f ? kInf : 100.f * u(rng);
        } else {
            x[0] = std::floor(8.f * u(rng)), x[1] = x[2] = 0.f;  // ties happen
            x[3] = a == 0.f ? 0.f : 1.f, x[4] = a == 0.f ? kInf : 100.f * u(rng);
        }
    }
    return f;
}

// Binary swap as the ranks would run it, with the exchanges done in memory; the pieces
// gathered into one image.
std::vector<float> binary_swap(const KdSplit& split, const VisibilityOrder& order,
                               CompositeOp op, std::vector<std::vector<float>> images,
                               std::size_t pixels) {
    const std::size_t c = std::size_t(channels(op));
    const int n = split.count();
    std::vector<CompositePlan> plans;
    for (int r = 0; r < n; ++r) plans.push_back(composite_plan(split, order, r, pixels));
    for (int r = 0; r < n; ++r)
        if (plans[std::size_t(r)].fold_from >= 0) {
            auto& mine = images[std::size_t(r)];
            const auto& theirs = images[std::size_t(plans[std::size_t(r)].fold_from)];
            if (plans[std::size_t(r)].fold_front)
                combine(op, mine.data(), theirs.data(), mine.data(), pixels);
            else
                combine(op, theirs.data(), mine.data(), mine.data(), pixels);
        }
    for (std::size_t round = 0;
         !plans[0].rounds.empty() && round < plans[0].rounds.size(); ++round) {
        const std::vector<std::vector<float>> before = images;
        for (int r = 0; r < n; ++r) {
            const CompositePlan& plan = plans[std::size_t(r)];
            if (plan.fold_to >= 0) continue;
            const SwapRound& s = plan.rounds[round];
            const SwapRound& back = plans[std::size_t(s.partner)].rounds[round];
            EXPECT_EQ(back.partner, r);
            EXPECT_EQ(back.give, s.keep);
            EXPECT_NE(back.front, s.front);
            float* mine = images[std::size_t(r)].data() + s.keep.begin * c;
            const float* theirs =
                before[std::size_t(s.partner)].data() + s.keep.begin * c;
            if (s.front)
                combine(op, mine, theirs, mine, s.keep.size());
            else
                combine(op, theirs, mine, mine, s.keep.size());
        }
    }
    std::vector<float> out(pixels * c, -1.f);
    std::vector<PixelRange> ranges = result_ranges(split, pixels);
    std::size_t covered = 0;
    for (int r = 0; r < n; ++r) {
        const PixelRange& range = ranges[std::size_t(r)];
        EXPECT_EQ(range, plans[std::size_t(r)].result);
        covered += range.size();
        std::copy(images[std::size_t(r)].begin() + std::ptrdiff_t(range.begin * c),
                  images[std::size_t(r)].begin() + std::ptrdiff_t(range.end * c),
                  out.begin() + std::ptrdiff_t(range.begin * c));
    }
    EXPECT_EQ(covered, pixels);
    return out;
}

TEST(BinarySwap, EqualsCompositingFrontToBack) {
    std::mt19937 rng(7);
    const std::size_t pixels = 37 * 23;
    for (int n = 1; n <= 9; ++n)
        for (CompositeOp op :
             {CompositeOp::Over, CompositeOp::Nearest, CompositeOp::Maximum})
            for (float azimuth : {10.f, 200.f}) {
                SCOPED_TRACE(testing::Message() << n << " ranks, op " << int(op));
                KdSplit split({40, 33, 50}, n);
                ViewSettings view;
                view.azimuth = azimuth, view.elevation = 35.f;
                view.projection =
                    n % 2 ? Projection::Perspective : Projection::Orthographic;
                VisibilityOrder order(Camera(view, {39, 32, 49}, 37, 23), {1, 1, 1});
                std::vector<std::vector<float>> images;
                for (int r = 0; r < n; ++r)
                    images.push_back(random_fragments(op, pixels, rng));
                std::vector<int> sequence = order.front_to_back(split);
                std::vector<float> expected = images[std::size_t(sequence[0])];
                for (std::size_t i = 1; i < sequence.size(); ++i)
                    combine(op, expected.data(), images[std::size_t(sequence[i])].data(),
                            expected.data(), pixels);
                std::vector<float> swapped =
                    binary_swap(split, order, op, images, pixels);
                ASSERT_EQ(swapped.size(), expected.size());
                for (std::size_t i = 0; i < expected.size(); ++i) {
                    if (swapped[i] == expected[i]) continue;  // infinite depths too
                    ASSERT_NEAR(swapped[i], expected[i], 1e-5f) << i;
                }
            }
}

TEST(Combine, OperatorsPickAndBlendAsDocumented) {
    const float front[5] = {0.2f, 0.1f, 0.f, 0.5f, 3.f},
                back[5] = {0.4f, 0.4f, 0.4f, 1.f, 2.f};
    float out[5];
    combine(CompositeOp::Over, front, back, out, 1);
    EXPECT_FLOAT_EQ(out[0], 0.4f);
    EXPECT_FLOAT_EQ(out[3], 1.f);
    combine(CompositeOp::Nearest, front, back, out, 1);
    EXPECT_EQ(out[4], 2.f);  // the back is nearer
    combine(CompositeOp::Maximum, front, back, out, 1);
    EXPECT_EQ(out[0], 0.4f);
    const float empty[5] = {9.f, 0.f, 0.f, 0.f, kInf};
    combine(CompositeOp::Maximum, empty, front, out, 1);
    EXPECT_EQ(out[0], 0.2f);  // a ray without samples has no maximum
}

// A whole volume rendered as n parts, each from its brick and ghosts only, composited in
// the view's order of the bricks.
Image render_in_parts(const Volume& whole, const Scene& input, int n) {
    const Scene scene = resolve_scene(input, whole);
    const KdSplit split(whole.dims(), n);
    const int ghost = ghost_voxels(scene);
    const CompositeOp op = composite_op(scene.mode);
    ValueRange combined{kInf, -kInf};
    std::vector<std::unique_ptr<FrameCache>> parts;
    for (int i = 0; i < n; ++i) {
        Volume part = cut_part(whole, split.with_ghosts(i, ghost));
        ValueRange r = finite_range(part);
        combined = {std::min(combined.min, r.min), std::max(combined.max, r.max)};
        parts.push_back(std::make_unique<FrameCache>(
            std::make_shared<const Volume>(std::move(part))));
    }
    const ValueRange range = whole_range(combined);
    float max_gradient = 0.f;
    for (int i = 0; i < n; ++i) {
        parts[std::size_t(i)]->accelerator().prepare(scene);
        if (const GradientField* g = parts[std::size_t(i)]->accelerator().gradients())
            max_gradient = std::max(
                max_gradient,
                brick_max_gradient(*g, split.brick(i), split.with_ghosts(i, ghost).lo));
    }
    const Vec3f extent = Vec3f(whole.dims() - Vec3i(1, 1, 1)) * whole.spacing();
    const VisibilityOrder order(
        Camera(scene.view, extent, scene.image.width, scene.image.height),
        whole.spacing());
    std::vector<float> image;
    for (int i : order.front_to_back(split)) {
        RenderOptions options =
            part_options({}, scene.mode, split.brick(i), split.with_ghosts(i, ghost),
                         whole.dims(), range, max_gradient);
        std::vector<float> f =
            to_fragments(parts[std::size_t(i)]->render(scene, options), op);
        if (image.empty())
            image = std::move(f);
        else
            combine(op, image.data(), f.data(), image.data(),
                    std::size_t(scene.image.width) * scene.image.height);
    }
    Image out = from_fragments(image, scene.image.width, scene.image.height, op);
    if (op == CompositeOp::Maximum) color_mip_values(out, scene, range);
    return out;
}

int max_difference(const Image& a, const Image& b, Rgba background) {
    std::vector<std::uint8_t> x = a.to_rgba8(background), y = b.to_rgba8(background);
    int worst = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        worst = std::max(worst, std::abs(x[i] - y[i]));
    return worst;
}

struct Case {
    const char* name;
    RenderMode mode;
    ShadingModel shading = ShadingModel::None;
    Interpolation interpolation = Interpolation::Linear;
    bool use_transfer_function = false;  // slicer, MIP
    bool preintegration = false;         // compositing
};

// Every mode, both projections, jitter on and off, early termination off: the parts'
// image is the one-process image within one step of 8 bits per channel.
void expect_parts_equal_whole(const Volume& volume, const Scene& base,
                              std::vector<int> counts) {
    const Case cases[] = {
        {"slicer", RenderMode::Slicer},
        {"slicer-tf", RenderMode::Slicer, ShadingModel::None, Interpolation::Cubic, true},
        {"mip", RenderMode::Mip},
        {"mip-tf-cubic", RenderMode::Mip, ShadingModel::None, Interpolation::Cubic, true},
        {"mip-nearest", RenderMode::Mip, ShadingModel::None, Interpolation::Nearest},
        {"composite", RenderMode::Composite},
        {"composite-phong-cubic", RenderMode::Composite, ShadingModel::Phong,
         Interpolation::Cubic},
        {"composite-phong-preintegrated", RenderMode::Composite, ShadingModel::Phong,
         Interpolation::Linear, false, true},
        {"iso-phong", RenderMode::Isosurface, ShadingModel::Phong},
        {"iso-nearest", RenderMode::Isosurface, ShadingModel::Gooch,
         Interpolation::Nearest},
        {"tf2d", RenderMode::TransferFunction2D, ShadingModel::Phong},
    };
    FrameCache whole(std::make_shared<const Volume>(volume));
    int largest = 0, differing = 0, images = 0;
    for (const Case& c : cases)
        for (Projection projection : {Projection::Orthographic, Projection::Perspective})
            for (bool jitter : {false, true}) {
                Scene scene = base;
                scene.mode = c.mode;
                scene.shading.model = c.shading;
                scene.sampling.interpolation = c.interpolation;
                scene.slicer.use_transfer_function = scene.mip.use_transfer_function =
                    c.use_transfer_function;
                scene.view.projection = projection;
                scene.sampling.jitter = jitter;
                scene.sampling.preintegration = c.preintegration;
                scene.sampling.early_termination = 1.f;
                const Image expected = whole.render(scene);
                for (int n : counts) {
                    SCOPED_TRACE(testing::Message()
                                 << c.name << ", " << to_string(projection)
                                 << (jitter ? ", jitter" : "") << ", " << n << " parts");
                    const Image parts = render_in_parts(volume, scene, n);
                    const int d = max_difference(expected, parts, scene.image.background);
                    EXPECT_LE(d, 1);
                    largest = std::max(largest, d), differing += d > 0, ++images;
                }
            }
    std::printf("largest difference %d/255; %d of %d images differ at all\n", largest,
                differing, images);
}

TEST(PartsRender, EqualsTheWholeOnAnObliqueView) {
    Scene scene;
    scene.image.width = scene.image.height = 40;
    scene.view.azimuth = 37.f, scene.view.elevation = 21.f;
    scene.transfer_function = ct_transfer_function(50.f, 150.f, 255.f);
    scene.iso.value = 150.f;
    Volume ct = cut_part(make_ct_like(48), {{2, 5, 1}, {45, 41, 46}});
    expect_parts_equal_whole(ct, scene, {2, 3, 5, 8});
}

// Along the axes the faces between bricks lie on sample planes of every ray, the case
// where a sample could be taken by both bricks or by neither.
TEST(PartsRender, EqualsTheWholeAlongTheAxes) {
    Scene scene;
    scene.image.width = scene.image.height = 40;
    scene.sampling.step = 0.5f;
    Volume ml = make_marschner_lobb(33);
    for (float azimuth : {0.f, 90.f}) {
        scene.view.azimuth = azimuth;
        expect_parts_equal_whole(ml, scene, {1, 4, 7});
    }
}

}  // namespace
}  // namespace volvis::distributed
