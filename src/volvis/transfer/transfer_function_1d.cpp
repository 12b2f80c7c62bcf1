#include "volvis/transfer/transfer_function_1d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "volvis/util/error.h"

namespace volvis {

namespace {

constexpr std::string_view kSubject = "transfer function";

bool is_unit(float c) { return c >= 0.f && c <= 1.f; }  // false for NaN

Rgba lerp(const Rgba& a, const Rgba& b, float t) {
    return {std::lerp(a.r, b.r, t), std::lerp(a.g, b.g, t), std::lerp(a.b, b.b, t),
            std::lerp(a.a, b.a, t)};
}

// The colour at `value` of the sorted points, `above` the first point above it
// (std::upper_bound).
Rgba color_at(const std::vector<ControlPoint>& points,
              std::vector<ControlPoint>::const_iterator above, float value) {
    if (above == points.begin()) return points.front().color;
    if (above == points.end()) return points.back().color;
    const ControlPoint& below = *(above - 1);
    float t = (value - below.value) / (above->value - below.value);
    return lerp(below.color, above->color, t);
}

}  // namespace

TransferFunction1D::TransferFunction1D(std::vector<ControlPoint> points)
    : points_(std::move(points)) {
    if (points_.size() < 2)
        throw Error(kSubject,
                    str_cat("needs at least 2 control points, got ", points_.size()));
    for (const ControlPoint& p : points_) {
        if (!std::isfinite(p.value))
            throw Error(kSubject,
                        str_cat("control point value ", p.value, " is not finite"));
        const Rgba& c = p.color;
        if (!is_unit(c.r) || !is_unit(c.g) || !is_unit(c.b) || !is_unit(c.a))
            throw Error(kSubject, str_cat("colour of the point at ", p.value,
                                          " has a component outside [0, 1]"));
    }
    std::sort(
        points_.begin(), points_.end(),
        [](const ControlPoint& a, const ControlPoint& b) { return a.value < b.value; });
    auto repeat = std::adjacent_find(
        points_.begin(), points_.end(),
        [](const ControlPoint& a, const ControlPoint& b) { return a.value == b.value; });
    if (repeat != points_.end())
        throw Error(kSubject,
                    str_cat("two control points share the value ", repeat->value));
}

// An empty function and a NaN value (a missing voxel in float data) give transparent
// black.
Rgba TransferFunction1D::evaluate(float value) const {
    if (points_.empty() || std::isnan(value)) return {};
    auto above =
        std::upper_bound(points_.begin(), points_.end(), value,
                         [](float v, const ControlPoint& p) { return v < p.value; });
    return color_at(points_, above, value);
}

std::vector<Rgba> TransferFunction1D::lookup_table(float lo, float hi, int n) const {
    if (n < 1)
        throw Error(kSubject, str_cat("lookup table size ", n, " is not positive"));
    std::vector<Rgba> table(std::size_t(n), Rgba{});
    if (hi < lo)
        throw Error(kSubject,
                    str_cat("lookup table range [", lo, ", ", hi, "] is reversed"));
    if (points_.empty() || std::isnan(lo) || std::isnan(hi)) return table;
    // std::lerp is monotonic, so the point above each entry's value only moves on: one
    // sweep over the points finds what evaluate() would.
    auto above = points_.begin();
    for (int i = 0; i < n; ++i) {
        // std::lerp is exact at both ends, so the last entry samples exactly `hi`.
        float t = n == 1 ? 0.f : float(i) / float(n - 1);
        const float value = std::lerp(lo, hi, t);
        while (above != points_.end() && !(value < above->value)) ++above;
        table[std::size_t(i)] = color_at(points_, above, value);
    }
    return table;
}

// ---- Presets --------------------------------------------------------------------------
//
// A preset lists points in data units. Points the preset anchors to the range ends come
// first, so that where a fixed point coincides with an end the end wins. The function is
// then restricted to the volume's range: points outside it are dropped and the range ends
// get the value the unrestricted function has there, so within the range nothing changes.
// For example "tudelft" on a volume of range [0, 150] becomes transparent up to 95 and a
// ramp to opaque white at 150 (the point at 210 lies outside and is dropped); on [300,
// 900] it is a ramp from transparent at 300 to opaque white at 900.

namespace {

constexpr Rgba kClear{0.f, 0.f, 0.f, 0.f};
constexpr Rgba kWhite{1.f, 1.f, 1.f, 1.f};

using PresetPoints = std::function<std::vector<ControlPoint>(ValueRange)>;

struct Preset {
    std::string_view name;
    PresetPoints points;
};

// The CT presets are written for raw 12-bit scanner units as in the Stanford CThead
// (range 0..3272: air near 0, skin and soft tissue about 500-900, bone above about 1200).
// A volume is taken to be in such units when its range starts near zero and ends within
// 12 bits above the bone threshold; any other range (8-bit data, Hounsfield units,
// floats) gets the points scaled linearly from [0, 3272] onto its range. For Hounsfield
// data
// (-1024..3071) that puts bone above about 480 HU and skin at about -400..100 HU.
constexpr float kCtReferenceMax = 3272.f;

bool is_ct_like(ValueRange range) {
    return range.min > -500.f && range.min <= 500.f && range.max >= 1500.f &&
           range.max <= 4096.f;
}

std::vector<ControlPoint> ct_points(ValueRange range, std::vector<ControlPoint> points) {
    if (is_ct_like(range)) return points;
    // std::lerp is exact at the ends, so the reference maximum lands on the range's.
    for (ControlPoint& p : points)
        p.value = std::lerp(range.min, range.max, p.value / kCtReferenceMax);
    return points;
}

const std::array<Preset, 5>& presets() {
    static const std::array<Preset, 5> kPresets{{
        {"tudelft",
         [](ValueRange r) -> std::vector<ControlPoint> {
             return {{r.min, kClear},
                     {r.max, kWhite},
                     {95.f, kClear},
                     {210.f, {1.f, 1.f, 1.f, 0.1f}}};
         }},
        {"tue",
         [](ValueRange) -> std::vector<ControlPoint> {
             return {{0.f, kClear},
                     {40.f, kClear},
                     {75.f, {1.f, 0.666f, 0.f, 1.f}},
                     {103.f, {0.f, 0.f, 0.f, 0.5f}},
                     {205.f, kClear}};
         }},
        // Bone: transparent below 1150, a quick rise to a fairly opaque ivory by 1350
        // (so that the bone surface stops rays within a few samples), white at the top.
        {"ct-bone",
         [](ValueRange r) {
             return ct_points(r, {{0.f, kClear},
                                  {1150.f, {0.9f, 0.85f, 0.75f, 0.f}},
                                  {1350.f, {0.95f, 0.9f, 0.8f, 0.5f}},
                                  {kCtReferenceMax, kWhite}});
         }},
        // Skin: air transparent up to 500, skin tone reaching 0.3 per step at 700 and
        // held through the soft tissue (the outermost layer hides what is beneath), then
        // bone.
        {"ct-skin",
         [](ValueRange r) {
             return ct_points(r, {{0.f, kClear},
                                  {500.f, {0.9f, 0.65f, 0.55f, 0.f}},
                                  {700.f, {0.9f, 0.65f, 0.55f, 0.3f}},
                                  {1150.f, {0.9f, 0.65f, 0.55f, 0.3f}},
                                  {1400.f, {0.95f, 0.92f, 0.85f, 0.8f}},
                                  {kCtReferenceMax, kWhite}});
         }},
        {"grey",
         [](ValueRange r) -> std::vector<ControlPoint> {
             return {{r.min, kClear}, {r.max, kWhite}};
         }},
    }};
    return kPresets;
}

// Sorts by value; of points sharing a value the first listed is kept.
std::vector<ControlPoint> sorted_unique(std::vector<ControlPoint> points) {
    auto by_value = [](const ControlPoint& a, const ControlPoint& b) {
        return a.value < b.value;
    };
    std::stable_sort(points.begin(), points.end(), by_value);
    auto same_value = [](const ControlPoint& a, const ControlPoint& b) {
        return a.value == b.value;
    };
    points.erase(std::unique(points.begin(), points.end(), same_value), points.end());
    return points;
}

TransferFunction1D restricted(const TransferFunction1D& f, ValueRange range) {
    std::vector<ControlPoint> points{{range.min, f.evaluate(range.min)}};
    for (const ControlPoint& p : f.points())
        if (p.value > range.min && p.value < range.max) points.push_back(p);
    points.push_back({range.max, f.evaluate(range.max)});
    return TransferFunction1D(std::move(points));
}

// A constant volume has min == max; give its function a range of non-zero width (one data
// unit, or the next float where one unit is below the float spacing).
ValueRange usable_range(ValueRange range) {
    if (!std::isfinite(range.min) || !std::isfinite(range.max) || range.min > range.max)
        throw Error(kSubject,
                    str_cat("invalid value range [", range.min, ", ", range.max, "]"));
    if (range.min == range.max)
        range.max = std::max(range.min + 1.f, std::nextafter(range.min, INFINITY));
    return range;
}

std::string known_preset_names() {
    std::string list;
    for (const Preset& p : presets()) list += str_cat(list.empty() ? "" : ", ", p.name);
    return list;
}

}  // namespace

TransferFunction1D transfer_function_preset(std::string_view name, ValueRange range) {
    for (const Preset& preset : presets()) {
        if (preset.name != name) continue;
        ValueRange usable = usable_range(range);
        TransferFunction1D full(sorted_unique(preset.points(usable)));
        return restricted(full, usable);
    }
    throw Error(str_cat("unknown transfer function preset '", name,
                        "' (known: ", known_preset_names(), ")"));
}

std::vector<std::string_view> transfer_function_preset_names() {
    std::vector<std::string_view> names;
    for (const Preset& p : presets()) names.push_back(p.name);
    return names;
}

TransferFunction1D ct_transfer_function(float skin, float bone, float top) {
    return TransferFunction1D({{0.f, {0.f, 0.f, 0.f, 0.f}},
                               {skin, {0.9f, 0.6f, 0.5f, 0.f}},
                               {skin * 1.3f, {0.9f, 0.6f, 0.5f, 0.02f}},
                               {bone, {0.95f, 0.85f, 0.75f, 0.05f}},
                               {bone * 1.2f, {1.f, 0.95f, 0.85f, 0.6f}},
                               {top, {1.f, 1.f, 1.f, 0.9f}}});
}

}  // namespace volvis
