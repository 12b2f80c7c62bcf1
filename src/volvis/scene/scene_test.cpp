#include "volvis/scene/scene.h"

#include <gtest/gtest.h>

#include "volvis/util/error.h"

namespace volvis {
namespace {

template <typename Enum, typename Parse>
void expect_names_round_trip(
    std::initializer_list<std::pair<Enum, std::string_view>> names, Parse parse) {
    for (const auto& [value, name] : names) {
        EXPECT_EQ(to_string(value), name);
        EXPECT_EQ(parse(name), value) << name;
    }
}

TEST(SceneNames, RoundTrip) {
    expect_names_round_trip<RenderMode>({{RenderMode::Slicer, "slicer"},
                                         {RenderMode::Mip, "mip"},
                                         {RenderMode::Composite, "composite"},
                                         {RenderMode::Isosurface, "iso"},
                                         {RenderMode::TransferFunction2D, "tf2d"}},
                                        parse_render_mode);
    expect_names_round_trip<Interpolation>({{Interpolation::Nearest, "nearest"},
                                            {Interpolation::Linear, "linear"},
                                            {Interpolation::Cubic, "cubic"}},
                                           parse_interpolation);
    expect_names_round_trip<Projection>({{Projection::Orthographic, "orthographic"},
                                         {Projection::Perspective, "perspective"}},
                                        parse_projection);
    expect_names_round_trip<ShadingModel>({{ShadingModel::None, "none"},
                                           {ShadingModel::Phong, "phong"},
                                           {ShadingModel::Gooch, "gooch"}},
                                          parse_shading_model);
}

std::string error_of(auto&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(SceneNames, UnknownNamesListTheKnownOnes) {
    EXPECT_EQ(error_of([] { parse_render_mode("foo"); }),
              "unknown render mode 'foo' (known: slicer, mip, composite, iso, tf2d, "
              "pathtrace)");
    EXPECT_EQ(error_of([] { parse_interpolation("Linear"); }),
              "unknown interpolation 'Linear' (known: nearest, linear, cubic)");
    EXPECT_EQ(error_of([] { parse_projection(""); }),
              "unknown projection '' (known: orthographic, perspective)");
    EXPECT_EQ(error_of([] { parse_shading_model("toon"); }),
              "unknown shading model 'toon' (known: none, phong, gooch)");
}

}  // namespace
}  // namespace volvis
