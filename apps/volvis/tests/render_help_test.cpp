// `volvis render --help` against the table of scene parameters it is made from.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "test_support.h"
#include "volvis/scene/scene_parameters.h"
#include "volvis/util/error.h"

namespace volvis {
namespace {

// The line of `volvis render --help` that starts with the flag.
std::string help_line(const std::string& help, std::string_view flag) {
    std::istringstream lines(help);
    for (std::string line; std::getline(lines, line);)
        if (line.starts_with(str_cat("  ", flag, " "))) return line;
    return "";
}

TEST(SceneParameters, RenderHelpGivesEachFlagsRangeAndDefaultFromTheTable) {
    testing::CommandResult r = testing::run_volvis("render --help");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    int flags = 0;
    for (const SceneParameter& p : scene_parameters()) {
        if (p.flag.empty()) continue;
        ++flags;
        std::string line = help_line(r.out, p.flag);
        ASSERT_NE(line, "") << p.flag;
        EXPECT_NE(line.find(p.help), std::string::npos) << line;
        if (p.holds<bool>()) continue;  // a switch only turns its field on
        std::string accepted =
            p.holds<std::optional<float>>() ? p.bounds.to_string() : accepted_values(p);
        EXPECT_NE(line.find(str_cat(": ", accepted, ", default ", default_text(p))),
                  std::string::npos)
            << line;
    }
    // The 16 `volvis render` had before the table, --clip-plane, --crop and
    // --flat-cut-faces, --light-azimuth and --light-elevation, --light-distance,
    // --shadows, --shadow-strength, --ao and --ao-radius, and path tracing's --samples,
    // --seed, --anisotropy, --light-intensity and --environment, and --preintegration.
    EXPECT_EQ(flags, 32);
    // A switch on by default says so, and takes a --no- flag to turn it off.
    EXPECT_NE(help_line(r.out, "--preintegration").find("(default)"), std::string::npos);
    EXPECT_NE(help_line(r.out, "--no-preintegration").find("Turn --preintegration off"),
              std::string::npos);
    EXPECT_EQ(help_line(r.out, "--jitter").find("(default)"), std::string::npos);
    EXPECT_NE(help_line(r.out, "--samples").find("1 to 1048576, default 32"),
              std::string::npos);
    EXPECT_NE(help_line(r.out, "--early-termination").find("(0, 1], default 0.95"),
              std::string::npos);
    EXPECT_NE(
        help_line(r.out, "--size").find(accepted_values(scene_parameter("image.width"))),
        std::string::npos);
    // Every key of a scene file, after the options.
    EXPECT_NE(r.out.find(scene_parameter_listing()), std::string::npos) << r.out;
}

}  // namespace
}  // namespace volvis
