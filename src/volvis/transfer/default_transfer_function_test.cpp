#include "volvis/transfer/default_transfer_function.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/render/renderer.h"
#include "volvis/viewer/opening_view.h"

namespace volvis {
namespace {

// What a blurred step from a background of value 10 to an object of value 70 gives over
// [0, 100): the two peaks, between them a plateau of partial volumes that is lowest at
// the boundary, 40 (with a ripple at 25 that is no peak), and a tail of 20 values above
// the object, one voxel each.
Histogram1D blurred_step_histogram() {
    Histogram1D histogram(100, {0.f, 100.f});
    auto add = [&](float v, int n) {
        for (int i = 0; i < n; ++i) histogram.add(v + 0.5f);
    };
    add(10.f, 1000);
    add(11.f, 400);
    add(12.f, 100);
    for (int v = 13; v < 68; ++v) add(float(v), 10 + std::abs(v - 40));
    add(25.f, 3);
    add(68.f, 100);
    add(69.f, 200);
    add(70.f, 300);
    add(71.f, 100);
    for (int v = 72; v < 92; ++v) add(float(v), 1);
    return histogram;
}

TEST(HistogramPeaks, FindTheObjectPeakAboveTheBackground) {
    HistogramPeaks peaks = find_histogram_peaks(blurred_step_histogram());
    EXPECT_TRUE(peaks.found_object_peak);
    EXPECT_NEAR(peaks.background, 10.5f, 1.f);
    EXPECT_NEAR(peaks.object, 70.5f, 1.f);
    EXPECT_NEAR(peaks.valley, 40.5f, 1.5f);
    // Above the valley lie 10 + ... voxels; the top 1% of them are the last 13 of the
    // tail (values 79 .. 91).
    EXPECT_NEAR(peaks.top, 78.5f, 1.f);
}

TEST(HistogramPeaks, WithoutAPeakTakeTheMedianAboveTheBackground) {
    // A background at 0 and a flat run of values 1 .. 99.
    Histogram1D histogram(100, {0.f, 100.f});
    for (int i = 0; i < 500; ++i) histogram.add(0.5f);
    for (float v = 1.5f; v < 100.f; v += 1.f) histogram.add(v);
    HistogramPeaks peaks = find_histogram_peaks(histogram);
    EXPECT_FALSE(peaks.found_object_peak);
    EXPECT_NEAR(peaks.object, 50.f, 1.5f);
    EXPECT_NEAR(peaks.valley, 25.f, 1.5f);
}

TEST(DefaultTransferFunctions, CoverTheObjectFromTheValleyToTheTop) {
    Histogram1D histogram = blurred_step_histogram();
    HistogramPeaks peaks = find_histogram_peaks(histogram);
    DefaultTransferFunctions d = default_transfer_functions(histogram);
    EXPECT_EQ(d.isovalue, peaks.valley);
    const TransferFunction1D& tf = d.transfer_function;
    EXPECT_EQ(tf.evaluate(10.5f).a, 0.f);  // the background is clear
    EXPECT_EQ(tf.evaluate(peaks.valley - 0.5f).a, 0.f);
    EXPECT_GT(tf.evaluate(peaks.valley + 1.f).a, 0.f);
    EXPECT_NEAR(tf.evaluate(peaks.object).a, 0.1f, 1e-6f);
    EXPECT_NEAR(tf.evaluate(peaks.top).a, 0.6f, 1e-6f);
    EXPECT_EQ(tf.evaluate(95.f).a, 0.f);  // the sparse top is clear
    ASSERT_EQ(d.transfer_function_2d.widgets().size(), 1u);
    const TriangleWidget& w = d.transfer_function_2d.widgets()[0];
    EXPECT_EQ(w.base, peaks.valley);
    EXPECT_NEAR(w.radius, 60.f, 1e-3f);
}

TEST(DefaultTransferFunctions, AreValidForAVolumeOfOneValue) {
    Volume constant({4, 4, 4}, VoxelType::Float32);
    std::fill_n(constant.data<float>(), constant.voxel_count(), 1e6f);
    constant.update_range();
    DefaultTransferFunctions d = default_transfer_functions(constant);
    EXPECT_EQ(d.isovalue, 1e6f);
    EXPECT_GE(d.transfer_function.points().size(), 2u);
}

// Each shared dataset with where its histogram and slices show its background and its
// object (values), and the share of all voxels above the default isovalue, counted
// directly: the object with whatever holds it, not the background (resolve_scene's
// isovalue, the middle of the range, encloses 0.1% of walnut, 0.06% of the tree and 4%
// of the head).
struct Dataset {
    const char* name;
    const char* path;
    float background_max;               // the background's peak lies below this
    ValueRange object;                  // the first object peak lies in here
    double enclosed_min, enclosed_max;  // the share of voxels above the isovalue
};

const Dataset kDatasets[] = {
    // A walnut in air: the air below 1000, the kernel and shell at 5500 .. 10000. It
    // lies on a holder (y = 3 .. 12) of the same values, between a container's thin
    // walls (the sparse values above 11000); the holder hides it from azimuth 0.
    {"walnut", "voreen/walnut.dat", 1000.f, {5500.f, 10000.f}, 0.1, 0.5},
    // The nucleon simulation's field: 0 around it, a shell of values about 190.
    {"nucleon", "voreen/nucleon.dat", 10.f, {170.f, 200.f}, 0.05, 0.5},
    // The Christmas tree CT: air about 0, the branches and needles at 900 .. 1100.
    {"christmas tree",
     "christmastree128x124x128.dat",
     100.f,
     {900.f, 1100.f},
     0.003,
     0.2},
    // The CT head: air about 0, skin and soft tissue at 1000 .. 1120.
    {"CThead", "CThead", 100.f, {1000.f, 1120.f}, 0.2, 0.6},
};

Volume read_dataset(const Dataset& d) {
    if (std::string(d.name) == "CThead") return testing::read_ct_head();
    return io::read_volume(testing::dataset_path(d.path));
}

double fraction_above(const Volume& volume, float threshold) {
    std::size_t above = 0;
    for (int z = 0; z < volume.dims().z; ++z)
        for (int y = 0; y < volume.dims().y; ++y)
            for (int x = 0; x < volume.dims().x; ++x)
                above += volume.value(x, y, z) > threshold;
    return double(above) / double(volume.voxel_count());
}

// The share of pixels clearly lit, and the spread of their brightness.
struct ImageStatistics {
    double lit = 0.0, spread = 0.0;
};

ImageStatistics image_statistics(const Image& image) {
    std::vector<float> lit;
    for (const Rgba& p : image.pixels())
        if (p.r + p.g + p.b > 0.05f) lit.push_back((p.r + p.g + p.b) / 3.f);
    ImageStatistics s;
    s.lit = double(lit.size()) / double(image.pixels().size());
    if (lit.empty()) return s;
    double mean = 0.0, square = 0.0;
    for (float v : lit) mean += v;
    mean /= double(lit.size());
    for (float v : lit) square += (v - mean) * (v - mean);
    s.spread = std::sqrt(square / double(lit.size()));
    return s;
}

TEST(DefaultTransferFunctions, ShowTheObjectOfEverySharedDataset) {
    VOLVIS_REQUIRE_DATASETS();
    for (const Dataset& d : kDatasets) {
        SCOPED_TRACE(d.name);
        auto volume = std::make_shared<const Volume>(read_dataset(d));
        HistogramPeaks peaks = find_histogram_peaks(Histogram1D::of(*volume, 256));
        EXPECT_TRUE(peaks.found_object_peak);
        EXPECT_LT(peaks.background, d.background_max);
        EXPECT_GE(peaks.object, d.object.min);
        EXPECT_LE(peaks.object, d.object.max);

        DefaultTransferFunctions defaults = default_transfer_functions(*volume);
        EXPECT_GT(defaults.isovalue, d.background_max);
        EXPECT_LT(defaults.isovalue, d.object.min);
        const double enclosed = fraction_above(*volume, defaults.isovalue);
        EXPECT_GT(enclosed, d.enclosed_min);
        EXPECT_LT(enclosed, d.enclosed_max);

        // What the whole box of the volume covers in the view the viewer opens it with.
        FrameCache frames(volume);
        Scene scene;
        scene.image.width = scene.image.height = 96;
        scene.view = viewer::opening_view(*volume, defaults.transfer_function);
        std::printf("%s: transmittance to the middle", d.name);
        for (int azimuth : {0, 90, 180, 270})
            std::printf(" %.3f", viewer::transmittance_to_centre(
                                     *volume, defaults.transfer_function, azimuth));
        std::printf(", opens from azimuth %g\n", scene.view.azimuth);
        scene.shading.model = ShadingModel::None;
        const ValueRange range = volume->range();
        scene.transfer_function = TransferFunction1D(
            {{range.min, {1.f, 1.f, 1.f, 1.f}}, {range.max, {1.f, 1.f, 1.f, 1.f}}});
        const double box = image_statistics(frames.render(scene)).lit;

        scene.shading = ShadingSettings{};
        scene.transfer_function = defaults.transfer_function;
        scene.transfer_function_2d = defaults.transfer_function_2d;
        scene.iso.value = defaults.isovalue;
        for (RenderMode mode : {RenderMode::Composite, RenderMode::Isosurface,
                                RenderMode::TransferFunction2D}) {
            SCOPED_TRACE(to_string(mode));
            scene.mode = mode;
            const ImageStatistics s = image_statistics(frames.render(scene));
            // Not empty: resolve_scene's isosurface (at the middle of the range) and
            // widget (at 3/4 of it) light 1/30 of the box on walnut or less.
            EXPECT_GT(s.lit, 0.05 * box);
            // Not a uniform block: resolve_scene's function (the TU Delft one) makes an
            // opaque grey block of walnut, of spread 0.073.
            EXPECT_GT(s.spread, 0.08);
        }
    }
}

// The walnut as the viewer opens it shows its nut as the nut looks with the holder cut
// away (a crop box from y = 13 up; the slices show the holder at y = 3 .. 12 and the nut
// above), over the pixels where the nut alone is mostly opaque; from azimuth 0, the
// holder's side, the image there is the holder's.
TEST(DefaultTransferFunctions, ShowTheWalnutsNutInFrontOfItsHolder) {
    VOLVIS_REQUIRE_DATASETS();
    auto volume = std::make_shared<const Volume>(read_dataset(kDatasets[0]));
    FrameCache frames(volume);
    const DefaultTransferFunctions defaults = default_transfer_functions(*volume);
    Scene scene;
    scene.image.width = scene.image.height = 96;
    scene.transfer_function = defaults.transfer_function;
    // The mean difference of the channels, and the mean opacity of the whole walnut,
    // over the nut's pixels.
    struct Comparison {
        double difference = 0.0, opacity = 0.0;
    };
    auto compare_with_the_nut_alone = [&](const ViewSettings& view) {
        scene.view = view;
        scene.clip.crop.reset();
        const Image whole = frames.render(scene);
        const Vec3f extent = Vec3f(volume->dims() - Vec3i(1, 1, 1)) * volume->spacing();
        scene.clip.crop = CropBox{{0.f, 13.f, 0.f}, extent};
        const Image nut = frames.render(scene);
        Comparison c;
        int pixels = 0;
        for (std::size_t i = 0; i < nut.pixels().size(); ++i) {
            const Rgba &n = nut.pixels()[i], &w = whole.pixels()[i];
            if (n.a < 0.5f) continue;
            ++pixels;
            c.difference += (std::abs(n.r - w.r) + std::abs(n.g - w.g) +
                             std::abs(n.b - w.b) + std::abs(n.a - w.a)) /
                            4.0;
            c.opacity += w.a;
        }
        EXPECT_GT(pixels, 96 * 96 / 10);  // the nut covers a good part of the image
        c.difference /= std::max(pixels, 1);
        c.opacity /= std::max(pixels, 1);
        return c;
    };
    const ViewSettings opening =
        viewer::opening_view(*volume, defaults.transfer_function);
    const Comparison opened = compare_with_the_nut_alone(opening);
    EXPECT_LT(opened.difference, 0.035);  // 0.018
    EXPECT_GT(opened.opacity, 0.8);       // 0.93: the nut is solid, not a ghost
    const Comparison usual = compare_with_the_nut_alone(ViewSettings{});
    EXPECT_GT(usual.difference, 0.07);  // 0.097
}

}  // namespace
}  // namespace volvis
