// Path tracing against what is known of light in a homogeneous slab: the transmittance
// exp(-sigma_t d), single scattering of a headlight, which has a closed form, and of a
// uniform environment, integrated by quadrature here; the Henyey-Greenstein phase
// function's normalisation, mean cosine and sampling; the Monte Carlo error's fall with
// the samples; and the determinism that the seed and the sample numbers give.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include "volvis/render/phase_function.h"
#include "volvis/render/renderer.h"
#include "volvis/util/error.h"
#include "volvis/util/random.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr int kSide = 33;  // voxels; the volume spans [0, 32] on each axis
// The slab: the voxels y = 8 ... 24 hold the medium; nearest reconstruction makes it
// fill y in [7.5, 24.5] exactly, 17 voxels thick, clear in front and behind.
constexpr float kSlabFront = 7.5f, kSlabBack = 24.5f;
constexpr float kThickness = kSlabBack - kSlabFront;
constexpr float kOpacity = 0.05f;  // per voxel, the reference step
const float kSigma = -std::log(1.f - kOpacity);

std::shared_ptr<const Volume> slab_volume() {
    Volume v({kSide, kSide, kSide}, VoxelType::UInt8);
    for (int z = 0; z < kSide; ++z)
        for (int y = 8; y <= 24; ++y)
            for (int x = 0; x < kSide; ++x)
                v.data<std::uint8_t>()[v.index(x, y, z)] = 100;
    v.update_range();
    return std::make_shared<const Volume>(std::move(v));
}

// The slab seen along +y (the default view) through one pixel at the centre of the
// face, with colour `albedo` and kOpacity for the medium, only the lights asked for.
Scene slab_scene(float albedo, float light, float environment) {
    Scene scene;
    scene.mode = RenderMode::PathTrace;
    scene.sampling.interpolation = Interpolation::Nearest;
    scene.transfer_function =
        TransferFunction1D({{0.f, {albedo, albedo, albedo, 0.f}},
                            {100.f, {albedo, albedo, albedo, kOpacity}}});
    scene.shading.light = {0.f, 0.f};  // a headlight: from the eye
    scene.pathtrace.light_intensity = light;
    scene.pathtrace.environment_intensity = environment;
    scene.image.width = scene.image.height = 1;
    return scene;
}

// The mean and standard error of the single pixel over `seeds` renders of `samples`
// samples each.
struct Estimate {
    Rgba mean;
    float error_r = 0.f, error_a = 0.f;  // of red and opacity
};
Estimate estimate(const std::shared_ptr<const Volume>& volume, Scene scene, int seeds,
                  int samples, const RenderOptions& options = {}) {
    FrameCache frames(volume);
    scene.pathtrace.samples = samples;
    std::vector<Rgba> pixels;
    for (int seed = 0; seed < seeds; ++seed) {
        scene.pathtrace.seed = seed;
        pixels.push_back(frames.render(scene, options).at(0, 0));
    }
    Estimate e;
    for (const Rgba& p : pixels)
        e.mean.r += p.r / float(seeds), e.mean.g += p.g / float(seeds),
            e.mean.b += p.b / float(seeds), e.mean.a += p.a / float(seeds);
    float var_r = 0.f, var_a = 0.f;
    for (const Rgba& p : pixels)
        var_r += (p.r - e.mean.r) * (p.r - e.mean.r) / float(seeds - 1),
            var_a += (p.a - e.mean.a) * (p.a - e.mean.a) / float(seeds - 1);
    e.error_r = std::sqrt(var_r / float(seeds));
    e.error_a = std::sqrt(var_a / float(seeds));
    return e;
}

TEST(PathTrace, AnAbsorbingSlabShowsTheBackgroundThroughItsTransmittance) {
    const auto volume = slab_volume();
    const float transmittance = std::exp(-kSigma * kThickness);  // 0.95^17 = 0.418
    for (bool skipping : {true, false}) {
        RenderOptions options;
        options.empty_space_skipping = skipping;
        const int seeds = 8, samples = 4096;
        const Estimate e =
            estimate(volume, slab_scene(0.f, 1.f, 1.f), seeds, samples, options);
        // Each sample is opaque (it collided) or clear: Bernoulli, 1 - T opaque.
        const float sigma =
            std::sqrt(transmittance * (1.f - transmittance) / float(seeds * samples));
        EXPECT_NEAR(1.f - e.mean.a, transmittance, 3.f * sigma) << skipping;
        EXPECT_EQ(e.mean.r, 0.f);  // no albedo, no light scattered
    }
}

TEST(PathTrace, AHeadlightScattersAsSingleScatteringInTheSlabPredicts) {
    // From depth s in the slab the light comes in and the scattered light goes out along
    // the same stretch s, so L = E p(-1) int_0^d sigma exp(-2 sigma s) ds = E p(-1) (1 -
    // exp(-2 tau)) / 2, p(-1) the phase function scattering straight back.
    const auto volume = slab_volume();
    const float tau = kSigma * kThickness, intensity = 10.f;
    for (float g : {0.f, 0.6f, -0.5f}) {
        Scene scene = slab_scene(1.f, intensity, 0.f);
        scene.pathtrace.anisotropy = g;
        const Estimate e = estimate(volume, scene, 16, 1024);
        const float expected = intensity * (1.f - g * g) /
                               (4.f * kPi * std::pow(1.f + g, 3.f)) *
                               (1.f - std::exp(-2.f * tau)) / 2.f;
        EXPECT_NEAR(e.mean.r, expected, 3.f * e.error_r) << g;
        EXPECT_GT(e.error_r, 0.f);
        EXPECT_EQ(e.mean.g, e.mean.r);  // a grey albedo
        EXPECT_NEAR(e.mean.a, 1.f - std::exp(-tau), 3.f * e.error_a) << g;
    }
}

// How far the slab's medium reaches from p along the unit direction w.
float medium_length(Vec3f p, Vec3f w) {
    const float lo[3] = {0.f, kSlabFront, 0.f}, hi[3] = {32.f, kSlabBack, 32.f};
    float t_exit = INFINITY;
    for (int a = 0; a < 3; ++a) {
        if (w[a] > 0.f) t_exit = std::min(t_exit, (hi[a] - p[a]) / w[a]);
        if (w[a] < 0.f) t_exit = std::min(t_exit, (lo[a] - p[a]) / w[a]);
    }
    return t_exit;
}

TEST(PathTrace, AUniformEnvironmentScattersAsQuadratureOfSingleScatteringPredicts) {
    // L = int_0^d sigma exp(-sigma s) int (L_env / 4 pi) exp(-sigma l(x_s, w)) dw ds,
    // with l the medium's length from the point x_s at depth s along w, by the midpoint
    // rule in s, cos(theta) and phi.
    const float environment = 2.f;
    const int n_s = 128, n_mu = 256, n_phi = 256;
    double expected = 0.0;
    for (int i = 0; i < n_s; ++i) {
        const float s = (float(i) + 0.5f) * kThickness / float(n_s);
        const Vec3f x{16.f, kSlabFront + s, 16.f};
        double seen = 0.0;
        for (int j = 0; j < n_mu; ++j) {
            const float mu = -1.f + (float(j) + 0.5f) * 2.f / float(n_mu);
            const float sine = std::sqrt(1.f - mu * mu);
            for (int k = 0; k < n_phi; ++k) {
                const float phi = (float(k) + 0.5f) * 2.f * kPi / float(n_phi);
                const Vec3f w{sine * std::cos(phi), mu, sine * std::sin(phi)};
                seen += std::exp(-kSigma * medium_length(x, w));
            }
        }
        seen /= double(n_mu) * double(n_phi);  // the mean over the sphere: / 4 pi
        expected +=
            kSigma * std::exp(-kSigma * s) * environment * seen * kThickness / n_s;
    }
    const Estimate e =
        estimate(slab_volume(), slab_scene(1.f, 0.f, environment), 16, 1024);
    EXPECT_NEAR(e.mean.r, float(expected), 3.f * e.error_r);
    // Single scattering of an environment seen through less than all of the medium.
    EXPECT_LT(expected, environment * (1.f - std::exp(-kSigma * kThickness)));
}

TEST(PathTrace, TheErrorFallsWithTheSquareRootOfTheSamples) {
    const auto volume = slab_volume();
    const float transmittance = std::exp(-kSigma * kThickness);
    FrameCache frames(volume);
    auto rms_error = [&](int samples) {
        Scene scene = slab_scene(0.f, 1.f, 1.f);
        scene.pathtrace.samples = samples;
        double sum = 0.0;
        const int seeds = 64;
        for (int seed = 0; seed < seeds; ++seed) {
            scene.pathtrace.seed = seed;
            const double error = 1.0 - frames.render(scene).at(0, 0).a - transmittance;
            sum += error * error;
        }
        return std::sqrt(sum / seeds);
    };
    // 16 times the samples: a quarter of the error (within what 64 seeds tell of it).
    const double ratio = rms_error(64) / rms_error(1024);
    EXPECT_GT(ratio, 3.0);
    EXPECT_LT(ratio, 5.3);
}

TEST(HenyeyGreenstein, IntegratesToOneWithMeanCosineG) {
    for (float g : {-0.8f, -0.3f, 0.f, 0.5f, 0.9f}) {
        // 2 pi int p(mu) dmu and 2 pi int mu p(mu) dmu, midpoint rule.
        const int n = 200000;
        double total = 0.0, mean = 0.0;
        for (int i = 0; i < n; ++i) {
            const float mu = -1.f + (float(i) + 0.5f) * 2.f / float(n);
            const double p = henyey_greenstein(mu, g) * 2.0 * kPi * 2.0 / n;
            total += p, mean += mu * p;
        }
        EXPECT_NEAR(total, 1.0, 1e-4) << g;
        EXPECT_NEAR(mean, g, 1e-4) << g;
    }
}

TEST(HenyeyGreenstein, SamplesHaveItsDensity) {
    const Vec3f d = normalize(Vec3f{0.3f, -0.5f, 0.8f});
    for (float g : {-0.6f, 0.f, 0.4f, 0.95f}) {
        Random random(7, 0, 0);
        const int n = 200000, bins = 10;
        std::vector<int> counts(bins, 0);
        double mean = 0.0;
        for (int i = 0; i < n; ++i) {
            const float u1 = random.uniform(), u2 = random.uniform();
            const Vec3f w = sample_henyey_greenstein(d, g, u1, u2);
            ASSERT_NEAR(length(w), 1.f, 1e-5f);
            const float mu = std::clamp(dot(w, d), -1.f, 1.f);
            mean += mu / n;
            ++counts[std::size_t(std::min(bins - 1, int((mu + 1.f) / 2.f * bins)))];
        }
        EXPECT_NEAR(mean, g, 3.0 / std::sqrt(double(n))) << g;  // |mu| <= 1
        // Each bin's share against the density's integral over it.
        for (int b = 0; b < bins; ++b) {
            double p = 0.0;
            const int steps = 1000;
            for (int i = 0; i < steps; ++i) {
                const float mu =
                    -1.f + (float(b) + (float(i) + 0.5f) / steps) * 2.f / bins;
                p += henyey_greenstein(mu, g) * 2.0 * kPi * (2.0 / bins) / steps;
            }
            const double share = double(counts[std::size_t(b)]) / n;
            EXPECT_NEAR(share, p, 3.0 * std::sqrt(p * (1.0 - p) / n) + 1e-6)
                << "g " << g << " bin " << b;
        }
    }
}

// A path-traced frame of the Marschner-Lobb volume, whose medium varies everywhere.
Scene marschner_lobb_scene() {
    Scene scene;
    scene.mode = RenderMode::PathTrace;
    scene.image.width = 40, scene.image.height = 32;
    scene.pathtrace.samples = 4;
    scene.pathtrace.anisotropy = 0.3f;
    return scene;
}

TEST(PathTrace, ImagesDependOnTheSeedAloneNotOnTheThreads) {
    const auto volume = std::make_shared<const Volume>(make_marschner_lobb(24));
    const Scene scene = marschner_lobb_scene();
    auto render_with = [&](int threads, int seed) {
        Scene seeded = scene;
        seeded.pathtrace.seed = seed;
        RenderOptions options;
        options.threads = threads;
        return render(volume, seeded, options);
    };
    const Image one = render_with(1, 0);
    EXPECT_TRUE(render_with(2, 0).pixels() == one.pixels());
    EXPECT_TRUE(render_with(3, 0).pixels() == one.pixels());
    EXPECT_TRUE(render_with(1, 0).pixels() == one.pixels());  // repeatable
    const Image other = render_with(2, 1);
    EXPECT_FALSE(other.pixels() == one.pixels());
    // The same light, within the noise: the seeds' means over the image agree.
    double a = 0.0, b = 0.0;
    for (std::size_t i = 0; i < one.pixels().size(); ++i)
        a += one.pixels()[i].r, b += other.pixels()[i].r;
    EXPECT_GT(a, 0.0);
    EXPECT_NEAR(a / b, 1.0, 0.1);
}

TEST(PathTrace, FramesAddSamplesToTheSumsOfThoseBefore) {
    const auto volume = std::make_shared<const Volume>(make_marschner_lobb(24));
    Scene scene = marschner_lobb_scene();
    FrameCache frames(volume);
    const Image whole = frames.render(scene);
    SampleAccumulation accumulation;
    RenderOptions options;
    options.accumulation = &accumulation;
    Image progressive;
    for (int count : {1, 2, 1}) {
        options.samples = count;
        progressive = frames.render(scene, options);
    }
    EXPECT_EQ(accumulation.samples, 4);
    EXPECT_TRUE(progressive.pixels() == whole.pixels());
    // A frame of another size cannot add to these sums.
    scene.image.width = 20;
    EXPECT_THROW(frames.render(scene, options), Error);
    EXPECT_EQ(accumulation.samples, 4);
}

TEST(PathTrace, ACancelledFrameLeavesTheSumsAsTheyWere) {
    const auto volume = std::make_shared<const Volume>(make_marschner_lobb(24));
    FrameCache frames(volume);
    SampleAccumulation accumulation;
    RenderOptions options;
    options.accumulation = &accumulation;
    frames.render(marschner_lobb_scene(), options);
    const std::vector<Rgba> sums(accumulation.sum.pixels().begin(),
                                 accumulation.sum.pixels().end());
    const std::atomic<bool> cancel{true};
    options.cancel = &cancel;
    RenderStats stats;
    frames.render(marschner_lobb_scene(), options, &stats);
    EXPECT_TRUE(stats.cancelled);
    EXPECT_EQ(accumulation.samples, 4);
    EXPECT_TRUE(std::equal(sums.begin(), sums.end(), accumulation.sum.pixels().begin()));
}

TEST(PathTrace, PartsOfAVolumeAreRefused) {
    const auto volume = std::make_shared<const Volume>(make_marschner_lobb(24));
    const Scene scene = resolve_scene(marschner_lobb_scene(), *volume);
    const Image in_front(scene.image.width, scene.image.height);
    RenderOptions brick, part, behind;
    brick.brick = IndexBox{{0.f, 0.f, 0.f}, {10.f, 23.f, 23.f}};
    part.part = VolumePart{{0, 0, 0}, volume->dims(), volume->range()};
    behind.in_front = &in_front;  // out-of-core rendering's parts behind those in front
    for (const RenderOptions* options : {&brick, &part, &behind}) {
        try {
            render(volume, scene, *options);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_STREQ(
                e.what(),
                "render: path tracing renders whole volumes, not parts or bricks");
        }
    }
}

}  // namespace
}  // namespace volvis
