// `volvis render --tf auto`: the transfer function that picks the volume's boundaries.
#include <gtest/gtest.h>

#include "test_support.h"
#include "volvis/io/png.h"
#include "volvis/scene/scene_json.h"
#include "volvis/transfer/boundary_transfer_function.h"
#include "volvis/volume/ct_phantom.h"

namespace volvis {
namespace {

using testing::run_volvis;
using testing::ScratchDir;

TEST(AutoTransferFunction, RendersTheBoundariesOfTheVolume) {
    ScratchDir dir;
    const std::string out = dir.file("auto.png"), scene = dir.file("scene.json");
    auto r = run_volvis("render builtin:ct-like:48 --size 48 --tf auto --dump-scene '" +
                        scene + "' -o '" + out + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The scene holds the analysis's function (to the precision of its JSON text).
    const TransferFunction1D expected =
        boundary_transfer_function(analyze_boundaries(make_ct_like(48)));
    const TransferFunction1D written = read_scene_file(scene).transfer_function;
    ASSERT_EQ(written.points().size(), expected.points().size());
    for (std::size_t i = 0; i < expected.points().size(); ++i) {
        EXPECT_NEAR(written.points()[i].value, expected.points()[i].value, 1e-3f);
        EXPECT_NEAR(written.points()[i].color.a, expected.points()[i].color.a, 1e-5f);
    }
    int lit = 0;
    const io::Rgba8Image image = io::read_png(out);
    for (std::size_t i = 0; i < image.pixels.size(); i += 4)
        lit += image.pixels[i] + image.pixels[i + 1] + image.pixels[i + 2] > 30;
    EXPECT_GT(lit, 48 * 48 / 10);  // the head's outer boundary covers about half
}

}  // namespace
}  // namespace volvis
