// `volvis render` end to end: the PNG it writes, scenes round-tripping through
// --dump-scene, and one-line errors with no output file on bad input.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string_view>
#include <vector>

#include "test_support.h"
#include "volvis/io/png.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"
#include "volvis/volume/phantoms.h"

namespace volvis {
namespace {

using testing::run_volvis;
using testing::ScratchDir;

int line_count(const std::string& text) {
    return int(std::count(text.begin(), text.end(), '\n'));
}

TEST(RenderCommand, WritesAPngOfTheRequestedSize) {
    ScratchDir dir;
    std::string out = dir.file("ml.png");
    auto r = run_volvis(
        "render builtin:marschner-lobb --mode iso --iso 0.5 --size 64x48 -o '" + out +
        "' --stats");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    io::Rgba8Image image = io::read_png(out);
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
    EXPECT_NE(r.out.find("samples"), std::string::npos);
    EXPECT_NE(r.out.find(" ms"), std::string::npos);
}

TEST(RenderCommand, DumpedSceneRendersTheSameImage) {
    ScratchDir dir;
    std::string a = dir.file("a.png"), b = dir.file("b.png"),
                scene = dir.file("scene.json");
    auto first = run_volvis(
        "render builtin:marschner-lobb --mode composite --interp cubic --azimuth 40 "
        "--elevation 20 --size 40 --shading gooch --boundary --tf grey --dump-scene '" +
        scene + "' -o '" + a + "'");
    ASSERT_EQ(first.exit_code, 0) << first.err;
    auto second = run_volvis("render builtin:marschner-lobb --scene '" + scene +
                             "' -o '" + b + "'");
    ASSERT_EQ(second.exit_code, 0) << second.err;
    EXPECT_EQ(io::read_png(a).pixels, io::read_png(b).pixels);
}

// Compositing pre-integrates by default; --no-preintegration, or a scene file's
// "preintegration": false, gives the image of sampling alone, byte for byte the one the
// library renders from the same scene with pre-integration off.
TEST(RenderCommand, NoPreintegrationGivesThePlainImage) {
    ScratchDir dir;
    const std::string common = "render builtin:marschner-lobb --size 48 --azimuth 30 ";
    auto render = [&](const std::string& flags, const std::string& name) {
        const std::string out = dir.file(name);
        auto r = run_volvis(common + flags + " -o '" + out + "'");
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return io::read_png(out).pixels;
    };
    const std::string scene = dir.file("plain.json");
    const auto off =
        render("--no-preintegration --dump-scene '" + scene + "'", "off.png");
    const Scene plain = read_scene_file(scene);
    ASSERT_FALSE(plain.sampling.preintegration);
    const Image library = FrameCache(std::make_shared<const Volume>(
                                         *make_builtin("builtin:marschner-lobb")))
                              .render(plain);
    EXPECT_EQ(off, library.to_rgba8(plain.image.background));
    testing::write_file(dir.file("off.json"),
                        R"({"sampling": {"preintegration": false}})");
    EXPECT_EQ(render("--scene '" + dir.file("off.json") + "'", "file.png"), off);
    const auto on = render("", "on.png");
    EXPECT_NE(on, off);
    EXPECT_EQ(render("--preintegration", "flag.png"), on);
    // The flag overrides the file; the two flags together are refused.
    EXPECT_EQ(
        render("--preintegration --scene '" + dir.file("off.json") + "'", "over.png"),
        on);
    const auto both = run_volvis(common + "--preintegration --no-preintegration -o '" +
                                 dir.file("both.png") + "'");
    EXPECT_NE(both.exit_code, 0);
    EXPECT_NE(both.err.find("--no-preintegration: contradicts --preintegration"),
              std::string::npos)
        << both.err;
    EXPECT_EQ(std::count(both.err.begin(), both.err.end(), '\n'), 1) << both.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("both.png")));
}

// Path tracing from the flags: the seed and the sample count decide the image, the
// thread count does not, and the light is what the flags make it.
TEST(RenderCommand, PathTracingDependsOnTheSeedAndSamplesNotTheThreads) {
    ScratchDir dir;
    auto render = [&](const std::string& flags) {
        const std::string out = dir.file("pt.png");
        auto r = run_volvis(
            "render builtin:marschner-lobb --mode pathtrace --size 32 "
            "--tf grey --anisotropy 0.4 --light-intensity 6 "
            "--environment 0.3 --light-azimuth 40 " +
            flags + " -o '" + out + "'");
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return io::read_png(out).pixels;
    };
    const auto one = render("--samples 8 --seed 3 --threads 1");
    EXPECT_EQ(render("--samples 8 --seed 3 --threads 3"), one);
    EXPECT_NE(render("--samples 8 --seed 4 --threads 1"), one);
    EXPECT_NE(render("--samples 9 --seed 3 --threads 1"), one);
}

// --tf with the slicer and MIP colours their values by the transfer function: one that
// maps every value of the sphere to opaque red makes the middle pixel red, where the
// grey ramp, without --tf, gives equal channels.
TEST(RenderCommand, TransferFunctionFlagColoursTheSlicerAndMip) {
    ScratchDir dir;
    const std::string tf = dir.file("red.json"), out = dir.file("out.png");
    testing::write_file(tf, R"([{"value": 0, "color": [1, 0, 0, 1]},
                                {"value": 100, "color": [1, 0, 0, 1]}])");
    for (const char* mode : {"slicer", "mip"}) {
        SCOPED_TRACE(mode);
        auto middle = [&](const std::string& flags) {
            auto r = run_volvis(str_cat("render builtin:sphere --size 33 --mode ", mode,
                                        flags, " -o '", out, "'"));
            EXPECT_EQ(r.exit_code, 0) << r.err;
            const io::Rgba8Image image = io::read_png(out);
            const std::size_t at = 4 * (16 * 33 + 16);
            return std::vector<int>(image.pixels.begin() + at,
                                    image.pixels.begin() + at + 4);
        };
        EXPECT_EQ(middle(str_cat(" --tf '", tf, "'")),
                  (std::vector<int>{255, 0, 0, 255}));
        const std::vector<int> grey = middle("");
        EXPECT_EQ(grey[0], grey[1]);
        EXPECT_EQ(grey[1], grey[2]);
    }
}

// Each --clip-plane adds a plane; the scene dumped holds them all, and the crop box.
TEST(RenderCommand, ClipPlanesAddUpAndTheCropBoxIsKept) {
    ScratchDir dir;
    const std::string scene = dir.file("scene.json"), out = dir.file("out.png");
    auto r =
        run_volvis(str_cat("render builtin:sphere:16 --size 16 --clip-plane 1,0,0,7 ",
                           "--clip-plane 0,0.5,0.5,-2 --crop 0,10,1,11,2,12 ",
                           "--dump-scene '", scene, "' -o '", out, "'"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string text = testing::read_file(scene);
    const auto compact = [](std::string s) {
        std::erase_if(s,
                      [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
        return s;
    };
    EXPECT_NE(compact(text).find(R"("planes":[{"distance":7.0,"normal":[1.0,0.0,0.0]},)"
                                 R"({"distance":-2.0,"normal":[0.0,0.5,0.5]}])"),
              std::string::npos)
        << text;
    EXPECT_NE(
        compact(text).find(R"("crop":{"max":[10.0,11.0,12.0],"min":[0.0,1.0,2.0]})"),
        std::string::npos)
        << text;
}

struct BadRender {
    const char* arguments;
    const char* message;  // part of the one line printed
};
// Failures show the arguments rather than the pointers' bytes.
void PrintTo(const BadRender& bad, std::ostream* out) { *out << bad.arguments; }

class RenderCommandErrors : public ::testing::TestWithParam<BadRender> {};

TEST_P(RenderCommandErrors, OneLineNonZeroExitAndNoOutput) {
    ScratchDir dir;
    std::string out = dir.file("out.png");
    testing::write_file(dir.file("bad.json"), "{\"sampling\": {\"step\": 0}}");
    testing::write_file(dir.file("syntax.json"), "{\"mode\": ");
    testing::write_file(dir.file("unknown.json"),
                        "{\"shading\": {\"phong\": {\"kx\": 1}}}");
    std::string args = GetParam().arguments;
    for (std::string::size_type at; (at = args.find("DIR")) != std::string::npos;)
        args.replace(at, 3, dir.path().string());
    auto r = run_volvis(args + " -o '" + out + "'");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    // Nothing else was left in the folder either (no temporary file).
    int files = 0;
    for (auto& entry : std::filesystem::directory_iterator(dir.path()))
        files += entry.is_regular_file();
    EXPECT_EQ(files, 3);
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, RenderCommandErrors,
    ::testing::Values(
        BadRender{"render builtin:sphere --step 0", "sampling.step: must be positive"},
        BadRender{"render builtin:sphere --step nan", "step"},
        BadRender{"render builtin:sphere --size 100000", "image.width"},
        BadRender{"render builtin:sphere --mode volume", "unknown render mode 'volume'"},
        // A name with a line break in it is still one line.
        BadRender{"render builtin:sphere --mode 'mi\np'", "unknown render mode 'mi\\np'"},
        BadRender{"render builtin:sphere --interp bicubic", "bicubic"},
        BadRender{"render builtin:sphere --tf nosuch.json", "nosuch.json"},
        BadRender{"render builtin:sphere --iso-color 1,2", "--iso-color"},
        BadRender{"render builtin:sphere --scene DIR/bad.json", "sampling.step"},
        BadRender{"render builtin:sphere --scene DIR/syntax.json", "syntax.json"},
        BadRender{"render builtin:sphere --scene DIR/unknown.json", "shading.phong.kx"},
        BadRender{"render builtin:teapot", "unknown built-in volume"},
        BadRender{"render builtin:sphere --clip-plane 1,0,0",
                  "--clip-plane: expected 4 numbers"},
        BadRender{"render builtin:sphere --clip-plane 0,0,0,1",
                  "clip.planes[0].normal: must not be zero"},
        BadRender{"render builtin:sphere --crop 0,1,0,1,0", "--crop: expected 6 numbers"},
        BadRender{"render builtin:sphere --crop 0,10,5,1,0,10",
                  "clip.crop.max: must be above min on every axis"},
        // A flag the mode does not read.
        BadRender{"render builtin:sphere --mode mip --iso 10",
                  "--iso: not used by --mode mip"},
        BadRender{"render builtin:sphere --mode composite --iso-color 1,0,0",
                  "--iso-color: not used by --mode composite"},
        BadRender{"render builtin:sphere --mode slicer --shading gooch",
                  "--shading: not used by --mode slicer"},
        BadRender{"render builtin:sphere --mode mip --boundary",
                  "--boundary: not used by --mode mip"},
        BadRender{"render builtin:sphere --mode slicer --step 0.5",
                  "--step: not used by --mode slicer"},
        BadRender{"render builtin:sphere --mode mip --no-preintegration",
                  "--preintegration: not used by --mode mip"},
        BadRender{"render builtin:sphere --mode iso --early-termination 0.5",
                  "--early-termination: not used by --mode iso"},
        BadRender{"render builtin:sphere --mode iso --tf grey",
                  "--tf: not used by --mode iso"},
        BadRender{"render builtin:sphere --mode tf2d --tf grey",
                  "--tf: not used by --mode tf2d"},
        BadRender{"render builtin:sphere --mode pathtrace --samples 0",
                  "pathtrace.samples: must be 1 to 1048576"},
        BadRender{"render builtin:sphere --mode pathtrace --samples 2.5",
                  "--samples: '2.5' is not a whole number"},
        BadRender{"render builtin:sphere --mode pathtrace --anisotropy 1",
                  "pathtrace.anisotropy: must be within (-1, 1)"},
        BadRender{"render builtin:sphere --mode composite --samples 4",
                  "--samples: not used by --mode composite"},
        BadRender{"render builtin:sphere --mode pathtrace --step 0.5",
                  "--step: not used by --mode pathtrace"},
        BadRender{"render DIR/missing.nrrd", "missing.nrrd"}),
    // Named by the arguments after "render", each run of other characters than letters
    // and digits one '_': builtin_sphere_step_0.
    [](const auto& info) {
        std::string_view arguments = info.param.arguments;
        if (arguments.starts_with("render ")) arguments.remove_prefix(7);
        std::string name;
        for (char c : arguments) {
            if (std::isalnum(static_cast<unsigned char>(c)))
                name += c;
            else if (!name.empty() && name.back() != '_')
                name += '_';
        }
        if (name.ends_with('_')) name.pop_back();
        return name;
    });

}  // namespace
}  // namespace volvis
