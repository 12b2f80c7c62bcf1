// `volvis quality` against what theory says of the filters and against an error computed
// here from the signal, by a reconstruction of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"
#include "volvis/io/png.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

using testing::ScratchDir;

nlohmann::json run_quality(const ScratchDir& dir, const std::string& steps) {
    const std::string json = dir.file("quality.json"), png = dir.file("quality.png");
    const testing::CommandResult r = testing::run_volvis(
        "quality --steps " + steps + " --json '" + json + "' --plot '" + png + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("tricubic"), std::string::npos) << r.out;
    const io::Rgba8Image plot = io::read_png(png);
    EXPECT_EQ(plot.width, 640);
    EXPECT_EQ(plot.height, 320);
    return nlohmann::json::parse(testing::read_file(json));
}

const nlohmann::json& row(const nlohmann::json& results, const std::string& filter,
                          const std::string& gradient, double step) {
    for (const nlohmann::json& r : results["results"])
        if (r["filter"] == filter && r["gradient"] == gradient && r["step"] == step)
            return r;
    ADD_FAILURE() << "no row " << filter << " " << gradient << " " << step;
    static const nlohmann::json none;
    return none;
}

// Reconstruction error falls with the filter's order: nearest (order 1) above linear
// (order 2) above Keys cubic (order 3), in values and in the normals of the central
// differences.
TEST(QualityCommand, ErrorsFallWithTheFilterOrder) {
    ScratchDir dir;
    const nlohmann::json results = run_quality(dir, "0.25,1");
    ASSERT_EQ(results["results"].size(), 8u);
    const std::string central = "central-differences";
    auto value = [&](const char* filter) {
        return row(results, filter, central, 0.25)["value_rms"].get<double>();
    };
    EXPECT_LT(value("cubic"), value("linear"));
    EXPECT_LT(value("linear"), value("nearest"));
    EXPECT_LT(row(results, "cubic", "tricubic", 0.25)["normal_rms_degrees"].get<double>(),
              row(results, "nearest", central, 0.25)["normal_rms_degrees"].get<double>());
}

// The nearest filter's RMS value error at a step of 1, found here by the geometry the
// command documents (quality_command.cpp) with rounding to the nearest voxel.
TEST(QualityCommand, NearestErrorMatchesAnIndependentSum) {
    ScratchDir dir;
    const nlohmann::json results = run_quality(dir, "1");
    const int n = 41, rays = 32;
    const Volume volume = make_marschner_lobb(n);
    const double lo = 2.0, hi = n - 1 - 2.0;
    const double norm = std::sqrt(0.3 * 0.3 + 0.2 * 0.2 + 1.0);
    const double d[3] = {0.3 / norm, 0.2 / norm, 1.0 / norm};
    double sum = 0.0;
    long samples = 0;
    for (int j = 0; j < rays; ++j)
        for (int i = 0; i < rays; ++i) {
            const double o[3] = {lo + (hi - lo) * (i + 0.5) / rays,
                                 lo + (hi - lo) * (j + 0.5) / rays, lo};
            double length = (hi - lo) / d[2];
            for (int a = 0; a < 2; ++a) length = std::min(length, (hi - o[a]) / d[a]);
            for (int k = 0; k < int(length); ++k) {
                double p[3];
                for (int a = 0; a < 3; ++a) p[a] = o[a] + d[a] * (k + 0.5);
                const float voxel =
                    volume.value(int(std::lround(p[0])), int(std::lround(p[1])),
                                 int(std::lround(p[2])));
                const Vec3f at(float(-1.0 + 2.0 * p[0] / (n - 1)),
                               float(-1.0 + 2.0 * p[1] / (n - 1)),
                               float(-1.0 + 2.0 * p[2] / (n - 1)));
                const double error = double(voxel) - marschner_lobb(at);
                sum += error * error;
                ++samples;
            }
        }
    const nlohmann::json& nearest = row(results, "nearest", "central-differences", 1.0);
    EXPECT_EQ(nearest["samples"].get<long>(), samples);
    EXPECT_NEAR(nearest["value_rms"].get<double>(), std::sqrt(sum / double(samples)),
                1e-4);
}

}  // namespace
}  // namespace volvis
