#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.h"
#include "volume_options.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/progress.h"
#include "volvis/volume/statistics.h"

namespace volvis::cli {

namespace {

constexpr int kHistogramBins = 16;
constexpr int kBarWidth = 40;

struct InfoArguments {
    std::string path;
    bool json = false;
    VolumeOptions volume;
};

// Bars are log-scaled: CT and simulation volumes are mostly background, and linear bars
// would show one full bar and fifteen empty ones.
int bar_length(std::uint64_t count, std::uint64_t max_count) {
    if (count == 0) return 0;
    double scale = std::log1p(double(count)) / std::log1p(double(max_count));
    return std::max(1, int(std::lround(scale * kBarWidth)));
}

std::string vector_text(Vec3d v) {
    char text[96];
    // + 0.0: a flipped axis's zero components print as 0, not -0.
    std::snprintf(text, sizeof text, "(%g, %g, %g)", v.x + 0.0, v.y + 0.0, v.z + 0.0);
    return text;
}

// The origin, the axes and the anatomical code ("LPS", "RAS") of a volume with an
// orientation; a frame without anatomy has no code.
void print_orientation_text(const Orientation& o) {
    std::printf("origin:  %s mm\n", vector_text(o.origin).c_str());
    std::printf("axes:    i %s, j %s, k %s (LPS)\n", vector_text(o.axes[0]).c_str(),
                vector_text(o.axes[1]).c_str(), vector_text(o.axes[2]).c_str());
    std::printf("anatomy: %s\n", o.patient
                                     ? anatomical_code(o.axes).c_str()
                                     : "none (the file's frame has no patient axes)");
}

void print_text(const std::string& path, const Volume& volume, double mean,
                const Histogram1D& histogram) {
    Vec3i d = volume.dims();
    Vec3f s = volume.spacing();
    std::printf("file:    %s\n", path.c_str());
    std::printf("dims:    %d x %d x %d\n", d.x, d.y, d.z);
    std::printf("spacing: %g x %g x %g\n", s.x, s.y, s.z);
    std::printf("type:    %s\n", std::string(to_string(volume.type())).c_str());
    if (volume.orientation()) print_orientation_text(*volume.orientation());
    std::printf("range:   %g .. %g\n", volume.range().min, volume.range().max);
    std::printf("mean:    %g\n", mean);
    std::printf("histogram (%d bins, bars log-scaled):\n", histogram.bin_count());
    for (int i = 0; i < histogram.bin_count(); ++i) {
        std::uint64_t count = histogram.count(i);
        std::printf(
            "  %12g .. %-12g %12llu %s\n", histogram.lower(i), histogram.lower(i + 1),
            static_cast<unsigned long long>(count),
            std::string(std::size_t(bar_length(count, histogram.max_count())), '#')
                .c_str());
    }
}

void print_json(const std::string& path, const Volume& volume, double mean,
                const Histogram1D& histogram) {
    Vec3i d = volume.dims();
    Vec3f s = volume.spacing();
    nlohmann::ordered_json bins = nlohmann::ordered_json::array();
    for (int i = 0; i < histogram.bin_count(); ++i)
        bins.push_back({{"lower", histogram.lower(i)},
                        {"upper", histogram.lower(i + 1)},
                        {"count", histogram.count(i)}});
    nlohmann::ordered_json info = {
        {"file", path},
        {"dims", {d.x, d.y, d.z}},
        {"spacing", {s.x, s.y, s.z}},
        {"type", to_string(volume.type())},
        {"range", {{"min", volume.range().min}, {"max", volume.range().max}}},
        {"mean", mean},
        {"histogram", bins},
    };
    if (const std::optional<Orientation>& o = volume.orientation()) {
        auto array = [](Vec3d v) {  // + 0.0: no -0 for a flipped axis's zeros
            return nlohmann::ordered_json{v.x + 0.0, v.y + 0.0, v.z + 0.0};
        };
        nlohmann::ordered_json orientation = {
            {"origin", array(o->origin)},
            {"axes", {array(o->axes[0]), array(o->axes[1]), array(o->axes[2])}},
            {"anatomy", o->patient ? nlohmann::ordered_json(anatomical_code(o->axes))
                                   : nlohmann::ordered_json(nullptr)}};
        info["orientation"] = orientation;
    }
    std::printf("%s\n", info.dump(2).c_str());
}

}  // namespace

void add_info_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("info",
                                   "Print the dimensions, spacing, type, value range, "
                                   "mean and histogram of a volume");
    auto args = std::make_shared<InfoArguments>();
    cmd->add_option("volume", args->path, "Volume file, slice stack or builtin:NAME[:N]")
        ->required();
    cmd->add_flag("--json", args->json, "Print the same as JSON");
    args->volume.add_to(*cmd);
    cmd->callback([args] {
        std::unique_ptr<ProgressReporter> bar = terminal_progress_bar(stderr);
        ScopedProgressReporter reporting(bar.get());
        Volume volume = io::read_volume(args->path, args->volume.read_options());
        double mean = mean_value(volume);
        Histogram1D histogram = Histogram1D::of(volume, kHistogramBins);
        if (args->json)
            print_json(args->path, volume, mean, histogram);
        else
            print_text(args->path, volume, mean, histogram);
    });
}

}  // namespace volvis::cli
