// Google Benchmark kernels of the renderer: sampling per filter and voxel type (one
// position at a time and in the renderer's packets), gradients, transfer-function lookup,
// whole rays per mode, and the peak of pure coherent tri-linear sampling that the
// renderer's samples/s are compared against (docs/performance.md).
//
// Sampling runs along parallel rays through the 256^3 CT-like volume in an oblique
// direction, one sample per voxel, so successive samples touch neighbouring cells as a
// renderer's do.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <memory>

#include "volvis/render/lookup_tables.h"
#include "volvis/render/min_max_grid.h"
#include "volvis/render/renderer.h"
#include "volvis/sample/filters.h"
#include "volvis/sample/gradient_field.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/util/simd.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis {
namespace {

constexpr int kSize = 256;
const Vec3f kDirection = normalize(Vec3f(0.8f, 0.5f, 0.33f));

// The CT-like volume converted to voxel type T (values kept), built once per type.
template <typename T>
const Volume& volume_of_type() {
    static const Volume volume = [] {
        Volume u8 = make_ct_like(kSize);
        Volume v({kSize, kSize, kSize}, VoxelTypeOf<T>::value);
        const std::uint8_t* in = u8.data<std::uint8_t>();
        T* out = v.data<T>();
        for (std::size_t i = 0; i < u8.voxel_count(); ++i) out[i] = T(in[i]);
        v.update_range();
        return v;
    }();
    return volume;
}

// The frames of BM_Ray share what they derive from the volume.
FrameCache& ct_frames() {
    static FrameCache frames(
        std::make_shared<const Volume>(volume_of_type<std::uint8_t>()));
    return frames;
}

// Calls sample(p) along rays of 256 samples that start on a grid across the volume.
template <typename Sample>
void march(benchmark::State& state, Sample sample) {
    const int samples_per_ray = 256;
    int ray = 0;
    float sum = 0.f;
    for (auto _ : state) {
        Vec3f p{8.f + float(ray % 64), 8.f + float((ray / 64) % 64), 4.f};
        ++ray;
        for (int k = 0; k < samples_per_ray; ++k, p += kDirection * 0.9f)
            sum += sample(p);
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * samples_per_ray);
}

// Filter: a filter template, taken with its default (32-bit) offsets.
template <template <typename...> class Filter, typename T>
void BM_Sample(benchmark::State& state) {
    const Volume& v = volume_of_type<T>();
    Filter<T> filter(v.data<T>(), v.dims());
    march(state, [&](Vec3f p) { return filter(p); });
}
BENCHMARK(BM_Sample<NearestFilter, std::uint8_t>);
BENCHMARK(BM_Sample<NearestFilter, std::uint16_t>);
BENCHMARK(BM_Sample<NearestFilter, float>);
BENCHMARK(BM_Sample<LinearFilter, std::uint8_t>);
BENCHMARK(BM_Sample<LinearFilter, std::uint16_t>);
BENCHMARK(BM_Sample<LinearFilter, std::int16_t>);
BENCHMARK(BM_Sample<LinearFilter, float>);
BENCHMARK(BM_Sample<CubicFilter, std::uint8_t>);
BENCHMARK(BM_Sample<CubicFilter, std::uint16_t>);
BENCHMARK(BM_Sample<CubicFilter, float>);

// The packet filters the renderer uses: kLanes coherent rays (4 x 4 neighbours with
// sixteen lanes, 4 x 2 with eight) in lock-step, as a packet of pixels marches.
template <template <typename...> class Filter, typename T>
void BM_SamplePacket(benchmark::State& state) {
    const Volume& v = volume_of_type<T>();
    Filter<T> filter(v.data<T>(), v.dims());
    const int samples_per_ray = 256;
    int packet = 0;
    simd::Float sum = simd::splat(0.f);
    for (auto _ : state) {
        simd::Int lane = simd::lane_index();
        simd::Float x = simd::to_float(lane % 4 + 8 + 4 * (packet % 16)),
                    y = simd::to_float(lane / 4 + 8 +
                                       simd::kLanes / 4 * ((packet / 16) % 16)),
                    z = simd::splat(4.f);
        ++packet;
        for (int k = 0; k < samples_per_ray; ++k) {
            sum += filter(x, y, z);
            x += kDirection.x * 0.9f, y += kDirection.y * 0.9f, z += kDirection.z * 0.9f;
        }
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * samples_per_ray * simd::kLanes);
}
BENCHMARK(BM_SamplePacket<LinearFilter, std::uint8_t>);
BENCHMARK(BM_SamplePacket<LinearFilter, std::uint16_t>);
BENCHMARK(BM_SamplePacket<LinearFilter, float>);
BENCHMARK(BM_SamplePacket<CubicFilter, std::uint8_t>);
BENCHMARK(BM_SamplePacket<CubicFilter, std::uint16_t>);

void BM_GradientFieldInterpolate(benchmark::State& state) {
    const GradientField& g = ct_frames().accelerator().prepare_gradients();
    march(state, [&](Vec3f p) { return g.interpolate(p).x; });
}
BENCHMARK(BM_GradientFieldInterpolate);

void BM_CubicGradient(benchmark::State& state) {
    const Volume& v = volume_of_type<std::uint8_t>();
    CubicFilter<std::uint8_t> filter(v.data<std::uint8_t>(), v.dims());
    march(state, [&](Vec3f p) { return filter.gradient(p).x; });
}
BENCHMARK(BM_CubicGradient);

void BM_TransferFunctionLookup(benchmark::State& state) {
    TransferFunction1D tf(
        {{0.f, {0, 0, 0, 0}}, {80.f, {1, 0.5f, 0.4f, 0.1f}}, {255.f, {1, 1, 1, 1}}});
    LookupTable1D lut(tf, 0.f, 255.f, 1.f);
    float v = 0.f, sum = 0.f;
    for (auto _ : state) {
        int i = lut.index(v);
        sum += lut.corrected_alpha(i) + lut.entry(i).r;
        v = v < 255.f ? v + 0.37f : 0.f;
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TransferFunctionLookup);

// Whole rays: a 128^2 frame of the CT-like volume on one thread, per mode; items are
// rays, and the samples/s counter is the renderer's own count.
void BM_Ray(benchmark::State& state, const char* mode, ShadingModel shading) {
    Scene scene;
    scene.mode = parse_render_mode(mode);
    scene.shading.model = shading;
    scene.sampling.preintegration = false;  // sample by sample
    scene.image.width = scene.image.height = 128;
    scene.view.azimuth = 30.f, scene.view.elevation = 20.f;
    scene.transfer_function = ct_transfer_function(50.f, 150.f, 255.f);
    scene.iso.value = 150.f;
    RenderOptions options;
    options.threads = 1;
    ct_frames().render(scene, options);  // derives what the volume needs, untimed
    std::uint64_t rays = 0, samples = 0;
    for (auto _ : state) {
        RenderStats stats;
        benchmark::DoNotOptimize(ct_frames().render(scene, options, &stats));
        rays += stats.rays, samples += stats.samples;
    }
    state.SetItemsProcessed(std::int64_t(rays));
    state.counters["samples/s"] =
        benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Ray, mip, "mip", ShadingModel::None);
BENCHMARK_CAPTURE(BM_Ray, composite, "composite", ShadingModel::None);
BENCHMARK_CAPTURE(BM_Ray, composite_phong, "composite", ShadingModel::Phong);
BENCHMARK_CAPTURE(BM_Ray, iso, "iso", ShadingModel::Phong);
BENCHMARK_CAPTURE(BM_Ray, tf2d, "tf2d", ShadingModel::Phong);
BENCHMARK_CAPTURE(BM_Ray, slicer, "slicer", ShadingModel::None);

// Editing: the two 64^2 frames (two threads) after the transfer function or the iso value
// changed: the first classifies the bricks, as every coarse frame of the viewer does
// while a control is dragged; the second makes the cell codes. Iterations alternate
// between two settings, so each classifies anew. Arguments: the CT-like volume's size
// (256: uint8, 512: 12-bit uint16), 0 for compositing or 1 for isosurfaces, and 0 for
// tri-linear or 1 for tri-cubic reconstruction.
void BM_Edit(benchmark::State& state) {
    const int n = int(state.range(0));
    const bool iso = state.range(1) == 1;
    const Interpolation interpolation =
        state.range(2) == 1 ? Interpolation::Cubic : Interpolation::Linear;
    static std::map<int, std::unique_ptr<FrameCache>> volumes;
    std::unique_ptr<FrameCache>& frames = volumes[n];
    if (!frames)
        frames =
            std::make_unique<FrameCache>(std::make_shared<const Volume>(make_ct_like(n)));
    const float full = n > 256 ? 4095.f : 255.f;
    Scene scenes[2];
    for (int i = 0; i < 2; ++i) {
        Scene& scene = scenes[i];
        scene.mode = iso ? RenderMode::Isosurface : RenderMode::Composite;
        scene.sampling.interpolation = interpolation;
        scene.sampling.preintegration = false;  // sample by sample
        scene.image.width = scene.image.height = 64;
        const float lo = full * (0.2f + 0.05f * float(i));
        scene.transfer_function = TransferFunction1D({{0.f, {0, 0, 0, 0}},
                                                      {lo, {1, 0.8f, 0.7f, 0.f}},
                                                      {lo + 0.1f * full, {1, 1, 1, 0.3f}},
                                                      {full, {1, 1, 1, 1}}});
        scene.iso.value = full * (0.35f + 0.1f * float(i));
    }
    RenderOptions options;
    options.threads = 2;
    for (const Scene& scene : scenes) frames->render(scene, options);  // grids, untimed
    int edit = 0;
    for (auto _ : state) {
        const Scene& scene = scenes[edit++ % 2];
        benchmark::DoNotOptimize(frames->render(scene, options));
        benchmark::DoNotOptimize(frames->render(scene, options));
    }
}
BENCHMARK(BM_Edit)
    ->ArgsProduct({{256, 512}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What a volume's first frame derives from it before it traces a ray, on all cores:
// the min/max grid of empty-space skipping (argument 1: 0 tri-linear, 1 tri-cubic; fine
// bricks), and the gradient field's largest magnitude (BM_GradientFieldMaximum). Argument
// 0 is the CT-like volume's size (256: uint8, 512: 12-bit uint16).
const Volume& ct_like_volume(int n) {
    static std::map<int, std::unique_ptr<const Volume>> volumes;
    std::unique_ptr<const Volume>& v = volumes[n];
    if (!v) v = std::make_unique<const Volume>(make_ct_like(n));
    return *v;
}

void BM_MinMaxGrid(benchmark::State& state) {
    const Volume& v = ct_like_volume(int(state.range(0)));
    const FilterTaps taps = state.range(1) == 1 ? FilterTaps::Cubic : FilterTaps::Corners;
    for (auto _ : state)
        benchmark::DoNotOptimize(MinMaxGrid(v, taps, MinMaxGrid::kFineBrick));
    state.SetItemsProcessed(state.iterations() * std::int64_t(v.voxel_count()));
}
BENCHMARK(BM_MinMaxGrid)
    ->ArgsProduct({{256, 512}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_GradientFieldMaximum(benchmark::State& state) {
    const Volume& v = ct_like_volume(int(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(GradientField(v).max_magnitude());
    state.SetItemsProcessed(state.iterations() * std::int64_t(v.voxel_count()));
}
BENCHMARK(BM_GradientFieldMaximum)
    ->Arg(256)
    ->Arg(512)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The peak: 16 parallel rays stepped together, tri-linear on uint8 with no clamping, no
// transfer function and no early exit; the loop over lanes is what the compiler turns
// into the CPU's widest vectors with one scalar load per tap and lane. Nothing a
// renderer does per sample is cheaper than this.
void BM_PeakCoherentTrilinear(benchmark::State& state) {
    constexpr int kLanes = 16, kSteps = 200;
    const Volume& v = volume_of_type<std::uint8_t>();
    const std::uint8_t* d = v.data<std::uint8_t>();
    const std::ptrdiff_t sy = kSize, sz = std::ptrdiff_t(kSize) * kSize;
    int ray = 0;
    float acc[kLanes] = {};
    for (auto _ : state) {
        float px[kLanes], py[kLanes], pz[kLanes];
        for (int l = 0; l < kLanes; ++l) {
            px[l] = 8.f + float((ray + l) % 32);
            py[l] = 8.f + float(((ray + l) / 32) % 32);
            pz[l] = 4.f;
        }
        ray += kLanes;
        for (int k = 0; k < kSteps; ++k) {
            for (int l = 0; l < kLanes; ++l) {
                int x = int(px[l]), y = int(py[l]), z = int(pz[l]);
                float fx = px[l] - float(x), fy = py[l] - float(y), fz = pz[l] - float(z);
                const std::uint8_t* c = d + x + sy * y + sz * z;
                float c00 = c[0] + fx * (float(c[1]) - c[0]);
                float c10 = c[sy] + fx * (float(c[sy + 1]) - c[sy]);
                float c01 = c[sz] + fx * (float(c[sz + 1]) - c[sz]);
                float c11 = c[sz + sy] + fx * (float(c[sz + sy + 1]) - c[sz + sy]);
                float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
                acc[l] += c0 + fz * (c1 - c0);
                px[l] += kDirection.x * 0.9f;
                py[l] += kDirection.y * 0.9f;
                pz[l] += kDirection.z * 0.9f;
            }
        }
        benchmark::DoNotOptimize(acc);
    }
    state.SetItemsProcessed(state.iterations() * kLanes * kSteps);
}
BENCHMARK(BM_PeakCoherentTrilinear);

}  // namespace
}  // namespace volvis

BENCHMARK_MAIN();
