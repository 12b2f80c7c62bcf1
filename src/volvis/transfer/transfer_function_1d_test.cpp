#include "volvis/transfer/transfer_function_1d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "volvis/util/error.h"

namespace volvis {
namespace {

constexpr Rgba kClear{0.f, 0.f, 0.f, 0.f};
constexpr Rgba kWhite{1.f, 1.f, 1.f, 1.f};

void expect_near(const Rgba& actual, const Rgba& expected, float tolerance = 1e-6f) {
    EXPECT_NEAR(actual.r, expected.r, tolerance);
    EXPECT_NEAR(actual.g, expected.g, tolerance);
    EXPECT_NEAR(actual.b, expected.b, tolerance);
    EXPECT_NEAR(actual.a, expected.a, tolerance);
}

std::string error_of(auto&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(TransferFunction1D, SortsPoints) {
    TransferFunction1D tf(
        {{50.f, kWhite}, {-10.f, kClear}, {20.f, {0.5f, 0.f, 0.f, 0.2f}}});
    ASSERT_EQ(tf.points().size(), 3u);
    EXPECT_EQ(tf.points()[0].value, -10.f);
    EXPECT_EQ(tf.points()[1].value, 20.f);
    EXPECT_EQ(tf.points()[2].value, 50.f);
    EXPECT_FALSE(tf.empty());
    EXPECT_TRUE(TransferFunction1D().empty());
}

TEST(TransferFunction1D, RejectsInvalidPoints) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_THROW(TransferFunction1D(std::vector<ControlPoint>{}), Error);
    EXPECT_THROW(TransferFunction1D({{0.f, kWhite}}), Error);
    EXPECT_THROW(TransferFunction1D({{nan, kWhite}, {1.f, kWhite}}), Error);
    EXPECT_THROW(TransferFunction1D({{0.f, kWhite}, {inf, kWhite}}), Error);
    EXPECT_THROW(TransferFunction1D({{0.f, {1.5f, 0.f, 0.f, 0.f}}, {1.f, kWhite}}),
                 Error);
    EXPECT_THROW(TransferFunction1D({{0.f, {0.f, 0.f, 0.f, -0.1f}}, {1.f, kWhite}}),
                 Error);
    EXPECT_THROW(TransferFunction1D({{0.f, {0.f, nan, 0.f, 0.f}}, {1.f, kWhite}}), Error);
    EXPECT_EQ(error_of([] {
                  TransferFunction1D({{3.f, kWhite}, {1.f, kClear}, {3.f, kClear}});
              }),
              "transfer function: two control points share the value 3");
}

TEST(TransferFunction1D, InterpolatesLinearlyAndClampsBeyondTheEnds) {
    TransferFunction1D tf(
        {{0.f, kClear}, {100.f, {1.f, 0.5f, 0.f, 1.f}}, {200.f, {0.f, 0.f, 1.f, 0.5f}}});
    expect_near(tf.evaluate(25.f), {0.25f, 0.125f, 0.f, 0.25f});
    expect_near(tf.evaluate(150.f), {0.5f, 0.25f, 0.5f, 0.75f});
    EXPECT_EQ(tf.evaluate(100.f), (Rgba{1.f, 0.5f, 0.f, 1.f}));
    EXPECT_EQ(tf.evaluate(-5.f), kClear);
    EXPECT_EQ(tf.evaluate(1e9f), (Rgba{0.f, 0.f, 1.f, 0.5f}));
    EXPECT_EQ(tf.evaluate(std::nanf("")), kClear);
    EXPECT_EQ(TransferFunction1D().evaluate(3.f), kClear);
}

TEST(TransferFunction1D, LookupTableSamplesEvenly) {
    TransferFunction1D tf({{0.f, kClear}, {100.f, kWhite}});
    std::vector<Rgba> table = tf.lookup_table(-100.f, 100.f, 5);  // -100, -50, 0, 50, 100
    ASSERT_EQ(table.size(), 5u);
    EXPECT_EQ(table[0], kClear);
    EXPECT_EQ(table[1], kClear);
    EXPECT_EQ(table[2], kClear);
    expect_near(table[3], {0.5f, 0.5f, 0.5f, 0.5f});
    EXPECT_EQ(table[4], kWhite);
    std::vector<Rgba> single = tf.lookup_table(25.f, 75.f, 1);
    ASSERT_EQ(single.size(), 1u);
    expect_near(single[0], {0.25f, 0.25f, 0.25f, 0.25f});
    EXPECT_THROW(tf.lookup_table(0.f, 1.f, 0), Error);
    EXPECT_THROW(tf.lookup_table(1.f, 0.f, 4), Error);
}

// Entries that land on control points, between them and beyond both ends, over a range
// wider than the points': each is the function's value there.
TEST(TransferFunction1D, LookupTableEntriesAreTheFunctionsValues) {
    TransferFunction1D tf({{10.f, kClear},
                           {20.f, {1.f, 0.f, 0.f, 0.25f}},
                           {20.5f, {0.f, 1.f, 0.f, 1.f}},
                           {40.f, kWhite}});
    const int n = 61;  // entry i at value i
    std::vector<Rgba> table = tf.lookup_table(0.f, 60.f, n);
    for (int i = 0; i < n; ++i)
        EXPECT_EQ(table[std::size_t(i)], tf.evaluate(float(i))) << i;
    EXPECT_EQ(table[20], (Rgba{1.f, 0.f, 0.f, 0.25f}));
    const float t = 9.5f / 19.5f;  // 30 between the points at 20.5 and 40
    expect_near(table[30], {t, 1.f, t, 1.f});
    EXPECT_EQ(table[5], kClear);
    EXPECT_EQ(table[60], kWhite);
}

std::vector<float> values_of(const TransferFunction1D& tf) {
    std::vector<float> values;
    for (const ControlPoint& p : tf.points()) values.push_back(p.value);
    return values;
}

TEST(TransferFunctionPreset, TuDelftOverAByteRange) {
    TransferFunction1D tf = transfer_function_preset("tudelft", {0.f, 255.f});
    EXPECT_EQ(tf.points(), (std::vector<ControlPoint>{{0.f, kClear},
                                                      {95.f, kClear},
                                                      {210.f, {1.f, 1.f, 1.f, 0.1f}},
                                                      {255.f, kWhite}}));
}

TEST(TransferFunctionPreset, TuDelftIsRestrictedToRangesWithoutItsPoints) {
    // Maximum below 210: the point at 210 falls outside; the ramp ends opaque at the max.
    EXPECT_EQ(
        transfer_function_preset("tudelft", {0.f, 150.f}).points(),
        (std::vector<ControlPoint>{{0.f, kClear}, {95.f, kClear}, {150.f, kWhite}}));
    // Minimum above 95: transparent at the minimum, 210 kept.
    EXPECT_EQ(transfer_function_preset("tudelft", {100.f, 1000.f}).points(),
              (std::vector<ControlPoint>{
                  {100.f, kClear}, {210.f, {1.f, 1.f, 1.f, 0.1f}}, {1000.f, kWhite}}));
    // Range above both: a plain ramp.
    EXPECT_EQ(transfer_function_preset("tudelft", {300.f, 900.f}).points(),
              (std::vector<ControlPoint>{{300.f, kClear}, {900.f, kWhite}}));
    // The maximum on 210: opaque white at the maximum wins.
    EXPECT_EQ(
        transfer_function_preset("tudelft", {0.f, 210.f}).points(),
        (std::vector<ControlPoint>{{0.f, kClear}, {95.f, kClear}, {210.f, kWhite}}));
    // Float data in [0, 1]: a ramp over the range.
    EXPECT_EQ(values_of(transfer_function_preset("tudelft", {0.f, 1.f})),
              (std::vector<float>{0.f, 1.f}));
}

TEST(TransferFunctionPreset, TuEindhovenAndItsRestriction) {
    const Rgba orange{1.f, 0.666f, 0.f, 1.f}, dark{0.f, 0.f, 0.f, 0.5f};
    EXPECT_EQ(transfer_function_preset("tue", {0.f, 255.f}).points(),
              (std::vector<ControlPoint>{{0.f, kClear},
                                         {40.f, kClear},
                                         {75.f, orange},
                                         {103.f, dark},
                                         {205.f, kClear},
                                         {255.f, kClear}}));
    // Range [50, 90]: the ends take the function's values there.
    TransferFunction1D cut = transfer_function_preset("tue", {50.f, 90.f});
    ASSERT_EQ(values_of(cut), (std::vector<float>{50.f, 75.f, 90.f}));
    float t = 10.f / 35.f;  // 50 lies 10 of the 35 units from 40 to 75
    expect_near(cut.points()[0].color, {t, 0.666f * t, 0.f, t});
    float u = 15.f / 28.f;  // 90 lies 15 of the 28 units from 75 to 103
    expect_near(cut.points()[2].color,
                {1.f - u, 0.666f * (1.f - u), 0.f, 1.f - 0.5f * u});
}

TEST(TransferFunctionPreset, CtPresetsUseScannerUnitsOnCtRanges) {
    TransferFunction1D bone = transfer_function_preset("ct-bone", {0.f, 3272.f});
    EXPECT_EQ(values_of(bone), (std::vector<float>{0.f, 1150.f, 1350.f, 3272.f}));
    EXPECT_EQ(bone.evaluate(800.f).a, 0.f);  // skin and soft tissue hidden
    EXPECT_NEAR(bone.evaluate(1250.f).a, 0.25f, 1e-6f);
    TransferFunction1D skin = transfer_function_preset("ct-skin", {0.f, 3272.f});
    EXPECT_EQ(skin.evaluate(300.f).a, 0.f);  // air
    EXPECT_NEAR(skin.evaluate(600.f).a, 0.15f, 1e-6f);
    EXPECT_NEAR(skin.evaluate(900.f).a, 0.3f, 1e-6f);
    EXPECT_GT(skin.evaluate(2000.f).a, 0.8f);  // bone
}

TEST(TransferFunctionPreset, CtPresetsScaleOntoOtherRanges) {
    // Byte data: the CThead range [0, 3272] maps onto [0, 255].
    TransferFunction1D bone = transfer_function_preset("ct-bone", {0.f, 255.f});
    float scale = 255.f / 3272.f;
    ASSERT_EQ(bone.points().size(), 4u);
    EXPECT_NEAR(bone.points()[1].value, 1150.f * scale, 1e-3f);
    EXPECT_EQ(bone.points()[3].value, 255.f);
    EXPECT_NEAR(bone.evaluate(1250.f * scale).a, 0.25f, 1e-5f);
    // Hounsfield units [-1024, 3071]: 1150 maps to -1024 + 1150 * 4095 / 3272.
    TransferFunction1D hu = transfer_function_preset("ct-bone", {-1024.f, 3071.f});
    EXPECT_NEAR(hu.points()[1].value, -1024.f + 1150.f * 4095.f / 3272.f, 1e-2f);
}

TEST(TransferFunctionPreset, GreyRampAndDegenerateRanges) {
    TransferFunction1D grey = transfer_function_preset("grey", {-5.f, 5.f});
    EXPECT_EQ(grey.points(), (std::vector<ControlPoint>{{-5.f, kClear}, {5.f, kWhite}}));
    expect_near(grey.evaluate(0.f), {0.5f, 0.5f, 0.5f, 0.5f});
    // A constant volume still gets a valid function, one unit wide.
    EXPECT_EQ(values_of(transfer_function_preset("grey", {7.f, 7.f})),
              (std::vector<float>{7.f, 8.f}));
    EXPECT_THROW(transfer_function_preset("grey", {5.f, 1.f}), Error);
    EXPECT_THROW(transfer_function_preset("grey", {std::nanf(""), 1.f}), Error);
}

TEST(TransferFunctionPreset, NamesAndUnknownName) {
    std::vector<std::string_view> expected{"tudelft", "tue", "ct-bone", "ct-skin",
                                           "grey"};
    EXPECT_EQ(transfer_function_preset_names(), expected);
    for (std::string_view name : expected) {
        EXPECT_FALSE(transfer_function_preset(name, {0.f, 255.f}).empty()) << name;
        EXPECT_FALSE(transfer_function_preset(name, {0.f, 3272.f}).empty()) << name;
        EXPECT_FALSE(transfer_function_preset(name, {-1.f, 1.f}).empty()) << name;
    }
    EXPECT_EQ(error_of([] {
                  transfer_function_preset("rainbow", {0.f, 1.f});
              }),
              "unknown transfer function preset 'rainbow' (known: tudelft, tue, ct-bone, "
              "ct-skin, grey)");
}

}  // namespace
}  // namespace volvis
