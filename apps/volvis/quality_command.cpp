// `volvis quality`: how closely each reconstruction filter and gradient reproduces the
// Marschner–Lobb signal, whose value and gradient are known everywhere
// (marschner_lobb(), marschner_lobb_gradient()). It samples the n^3 volume along rays
// as the renderer does, at each of several steps, and reports per filter, gradient and
// step the RMS error of the values at the samples, of each ray's mean value (what the
// samples make of the integral along the ray, against the signal's own mean there), and
// of the normals' directions (degrees), as a table, a PNG plot and optionally JSON.
//
// The rays, in the volume's index space: kRays x kRays of them, parallel to
// kDirection, starting on the face z = kMargin at x, y = kMargin + (n - 1 - 2 kMargin)
// (i + 1/2) / kRays, each through the box [kMargin, n - 1 - kMargin]^3 (which keeps the
// cubic filter's taps and the central differences inside the volume). A ray of length L
// in the box takes K = floor(L / step) samples at (k + 1/2) step, k < K; its mean is
// compared with the signal's mean over [0, K step]. Voxel i lies at -1 + 2 i / (n - 1)
// of the signal's domain.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "volvis/io/png.h"
#include "volvis/sample/filters.h"
#include "volvis/sample/gradient_field.h"
#include "volvis/scene/scene.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/same_file.h"
#include "volvis/volume/phantoms.h"

namespace volvis::cli {

namespace {

constexpr int kRays = 32;
constexpr float kMargin = 2.f;
const Vec3f kDirection = normalize(Vec3f{0.3f, 0.2f, 1.f});
// Below this fraction of the largest gradient of the signal a normal is not defined well
// enough to measure.
constexpr float kFlatGradient = 1e-3f;

struct QualityArguments {
    int size = 41;
    std::vector<float> steps{0.125f, 0.25f, 0.5f, 1.f, 2.f};
    std::string plot = "quality.png", json;
};

// One line of the table.
struct QualityRow {
    Interpolation filter;
    bool cubic_gradient;  // the cubic filter's own gradient, not central differences
    float step;
    double value_rms = 0.0, ray_mean_rms = 0.0, normal_rms_degrees = 0.0;
    std::uint64_t samples = 0;
};

const char* gradient_name(bool cubic_gradient) {
    return cubic_gradient ? "tricubic" : "central-differences";
}

// The signal at index-space position p of an n^3 volume.
Vec3f signal_position(Vec3f p, int n) {
    return Vec3f(-1.f, -1.f, -1.f) + p * (2.f / float(n - 1));
}

// The squared errors of one filter and gradient at one step, summed over every ray.
template <typename Filter, typename Gradient>
QualityRow measure(const Filter& filter, const Gradient& gradient, int n, float step,
                   QualityRow row) {
    const float lo = kMargin, hi = float(n - 1) - kMargin;
    double value_sum = 0.0, ray_sum = 0.0, angle_sum = 0.0;
    std::uint64_t rays = 0, normals = 0;
    for (int j = 0; j < kRays; ++j)
        for (int i = 0; i < kRays; ++i) {
            const Vec3f origin{lo + (hi - lo) * (float(i) + 0.5f) / kRays,
                               lo + (hi - lo) * (float(j) + 0.5f) / kRays, lo};
            // Where the ray leaves the box: through z = hi, or a side face.
            float length = (hi - lo) / kDirection.z;
            for (int a = 0; a < 2; ++a)
                if (kDirection[a] != 0.f)
                    length =
                        std::min(length, ((kDirection[a] > 0.f ? hi : lo) - origin[a]) /
                                             kDirection[a]);
            const int count = int(length / step);
            if (count == 0) continue;
            double sampled = 0.0;
            for (int k = 0; k < count; ++k) {
                const Vec3f p = origin + kDirection * ((float(k) + 0.5f) * step);
                const float value = filter(p);
                const double error =
                    double(value) - marschner_lobb(signal_position(p, n));
                value_sum += error * error;
                sampled += value;
                const Vec3f g = gradient(p),
                            truth = marschner_lobb_gradient(signal_position(p, n));
                if (volvis::length(truth) < kFlatGradient || volvis::length(g) == 0.f)
                    continue;
                const double cosine = double(dot(g, truth)) /
                                      (double(volvis::length(g)) * volvis::length(truth));
                const double degrees =
                    std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / M_PI;
                angle_sum += degrees * degrees;
                ++normals;
            }
            // The signal's mean over [0, count step], by the midpoint rule at 1/50 voxel.
            const int fine = count * std::max(1, int(std::ceil(step * 50.f)));
            const float h = float(count) * step / float(fine);
            double exact = 0.0;
            for (int k = 0; k < fine; ++k)
                exact += marschner_lobb(
                    signal_position(origin + kDirection * ((float(k) + 0.5f) * h), n));
            const double error = sampled / count - exact / fine;
            ray_sum += error * error;
            ++rays;
            row.samples += std::uint64_t(count);
        }
    row.value_rms =
        std::sqrt(value_sum / double(std::max<std::uint64_t>(row.samples, 1)));
    row.ray_mean_rms = std::sqrt(ray_sum / double(std::max<std::uint64_t>(rays, 1)));
    row.normal_rms_degrees =
        std::sqrt(angle_sum / double(std::max<std::uint64_t>(normals, 1)));
    return row;
}

std::vector<QualityRow> measure_all(const Volume& volume,
                                    const std::vector<float>& steps) {
    const int n = volume.dims().x;
    const float* voxels = volume.data<float>();
    const GradientField central(volume);
    auto central_gradient = [&](Vec3f p) { return central.interpolate(p); };
    const NearestFilter<float> nearest(voxels, volume.dims());
    const LinearFilter<float> linear(voxels, volume.dims());
    const CubicFilter<float> cubic(voxels, volume.dims());
    std::vector<QualityRow> rows;
    for (float step : steps) {
        rows.push_back(measure(nearest, central_gradient, n, step,
                               {Interpolation::Nearest, false, step}));
        rows.push_back(measure(linear, central_gradient, n, step,
                               {Interpolation::Linear, false, step}));
        rows.push_back(measure(cubic, central_gradient, n, step,
                               {Interpolation::Cubic, false, step}));
        rows.push_back(measure(cubic, [&](Vec3f p) { return cubic.gradient(p); }, n, step,
                               {Interpolation::Cubic, true, step}));
    }
    return rows;
}

// ---- The plot ---------------------------------------------------------------------------

struct Rgb8 {
    std::uint8_t r, g, b;
};

// An RGB canvas with lines, enough for two panels of curves.
class Canvas {
  public:
    Canvas(int width, int height)
        : width_(width), height_(height), pixels_(std::size_t(width) * height * 4, 255) {}

    void set(int x, int y, Rgb8 c) {
        if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
        std::uint8_t* p = &pixels_[(std::size_t(y) * width_ + x) * 4];
        p[0] = c.r, p[1] = c.g, p[2] = c.b;
    }
    // A line two pixels thick, by steps of at most a pixel along its longer axis.
    void line(float x0, float y0, float x1, float y1, Rgb8 c) {
        const int steps =
            int(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
        for (int i = 0; i <= steps; ++i) {
            const float t = float(i) / float(steps);
            const int x = int(std::lround(std::lerp(x0, x1, t))),
                      y = int(std::lround(std::lerp(y0, y1, t)));
            set(x, y, c), set(x + 1, y, c), set(x, y + 1, c), set(x + 1, y + 1, c);
        }
    }
    void box(int x0, int y0, int x1, int y1, Rgb8 c) {
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) set(x, y, c);
    }
    io::Rgba8Image image() && { return {width_, height_, std::move(pixels_)}; }

  private:
    int width_, height_;
    std::vector<std::uint8_t> pixels_;
};

struct Series {
    Interpolation filter;
    bool cubic_gradient;
    Rgb8 color;
};
constexpr std::array<Series, 4> kSeries{{{Interpolation::Nearest, false, {220, 50, 40}},
                                         {Interpolation::Linear, false, {40, 150, 60}},
                                         {Interpolation::Cubic, false, {40, 80, 220}},
                                         {Interpolation::Cubic, true, {150, 60, 180}}}};

// Two panels, the value error at the samples (left) and the normal error (right), each
// over log2 of the step, from 0 up to the panel's largest error; one line per series
// (legend: the colours of kSeries, in the corner boxes, in the order of the table).
io::Rgba8Image plot(const std::vector<QualityRow>& rows,
                    const std::vector<float>& steps) {
    constexpr int kPanel = 320, kPad = 36;
    Canvas canvas(2 * kPanel, kPanel);
    const auto [lo_step, hi_step] = std::minmax_element(steps.begin(), steps.end());
    const float x_lo = std::log2(*lo_step), x_hi = std::log2(*hi_step);
    auto draw_panel = [&](int left, double QualityRow::*error) {
        double top = 0.0;
        for (const QualityRow& r : rows) top = std::max(top, r.*error);
        top = top > 0.0 ? top * 1.1 : 1.0;
        const int x0 = left + kPad, x1 = left + kPanel - kPad / 2, y0 = kPanel - kPad,
                  y1 = kPad / 2;
        auto x_of = [&](float step) {
            return x_hi > x_lo ? x0 + (x1 - x0) * (std::log2(step) - x_lo) / (x_hi - x_lo)
                               : 0.5f * float(x0 + x1);
        };
        auto y_of = [&](double e) { return float(y0 + (y1 - y0) * (e / top)); };
        const Rgb8 axis{0, 0, 0}, tick{160, 160, 160};
        canvas.line(float(x0), float(y0), float(x1), float(y0), axis);
        canvas.line(float(x0), float(y0), float(x0), float(y1), axis);
        for (float step : steps)
            canvas.box(int(x_of(step)), y0 + 2, int(x_of(step)) + 1, y0 + 6, tick);
        for (int i = 0; i < int(kSeries.size()); ++i) {
            const Series& s = kSeries[std::size_t(i)];
            float last_x = 0.f, last_y = 0.f;
            bool first = true;
            for (const QualityRow& r : rows) {
                if (r.filter != s.filter || r.cubic_gradient != s.cubic_gradient)
                    continue;
                const float x = x_of(r.step), y = y_of(r.*error);
                if (!first) canvas.line(last_x, last_y, x, y, s.color);
                canvas.box(int(x) - 2, int(y) - 2, int(x) + 2, int(y) + 2, s.color);
                last_x = x, last_y = y, first = false;
            }
            canvas.box(x1 - 12, y1 + 10 * i, x1 - 4, y1 + 10 * i + 6, s.color);
        }
    };
    draw_panel(0, &QualityRow::value_rms);
    draw_panel(kPanel, &QualityRow::normal_rms_degrees);
    return std::move(canvas).image();
}

void run_quality(const QualityArguments& a) {
    const std::string spec = str_cat("builtin:marschner-lobb:", a.size);
    const Volume volume = make_marschner_lobb(a.size);
    const std::vector<QualityRow> rows = measure_all(volume, a.steps);
    std::FILE* table = is_standard_output(a.json) ? stderr : stdout;
    std::fprintf(table, "%s, %d x %d rays\n", spec.c_str(), kRays, kRays);
    std::fprintf(table, "%-8s %-20s %6s %10s %10s %10s %9s\n", "filter", "gradient",
                 "step", "value RMS", "ray RMS", "normal RMS", "samples");
    nlohmann::json results = nlohmann::json::array();
    for (const QualityRow& r : rows) {
        std::fprintf(table, "%-8s %-20s %6.3f %10.5f %10.5f %9.3f° %9llu\n",
                     std::string(to_string(r.filter)).c_str(),
                     gradient_name(r.cubic_gradient), r.step, r.value_rms, r.ray_mean_rms,
                     r.normal_rms_degrees, static_cast<unsigned long long>(r.samples));
        results.push_back({{"filter", to_string(r.filter)},
                           {"gradient", gradient_name(r.cubic_gradient)},
                           {"step", r.step},
                           {"value_rms", r.value_rms},
                           {"ray_mean_rms", r.ray_mean_rms},
                           {"normal_rms_degrees", r.normal_rms_degrees},
                           {"samples", r.samples}});
    }
    if (!a.plot.empty()) io::write_png(a.plot, plot(rows, a.steps));
    if (!a.json.empty()) {
        AtomicFile file(a.json);
        file.stream() << nlohmann::json{{"volume", spec},
                                        {"rays", kRays * kRays},
                                        {"results", results}}
                             .dump(2)
                      << "\n";
        file.commit();
    }
}

}  // namespace

void add_quality_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "quality",
        "Reconstruction error of every filter and gradient on the Marschner-Lobb signal");
    auto a = std::make_shared<QualityArguments>();
    cmd->add_option("--size", a->size,
                    "Voxels along each axis of the volume (default 41)")
        ->check(CLI::Range(8, 512));
    cmd->add_option("--steps", a->steps,
                    "Steps along the rays, in voxels (default 0.125,0.25,0.5,1,2)")
        ->delimiter(',')
        ->check(CLI::Range(0.01f, 8.f));
    cmd->add_option(
        "--plot", a->plot,
        "Write the plot as PNG to this file (default quality.png; \"\" for none)");
    cmd->add_option("--json", a->json,
                    "Write the results as JSON to this file (- for standard output, the "
                    "table then going to stderr)");
    cmd->callback([a] {
        std::vector<std::string> outputs;
        for (const std::string* output : {&a->plot, &a->json})
            if (!output->empty()) outputs.push_back(*output);
        check_outputs_spare_inputs(outputs, {});
        run_quality(*a);
    });
}

}  // namespace volvis::cli
