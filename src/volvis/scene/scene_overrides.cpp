#include "volvis/scene/scene_overrides.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "volvis/scene/scene_json.h"
#include "volvis/transfer/boundary_transfer_function.h"
#include "volvis/util/error.h"

namespace volvis {

namespace {

nlohmann::json::json_pointer pointer_of(std::string_view path) {
    std::string pointer = str_cat("/", path);
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    return nlohmann::json::json_pointer(pointer);
}

// A whole number in decimal, all of `text`; throws Error naming `option` otherwise.
long long parse_integer(std::string_view option, std::string_view text) {
    long long value = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || ptr != text.data() + text.size() || text.empty())
        throw Error(option, str_cat("'", text, "' is not a whole number"));
    return value;
}

}  // namespace

std::vector<float> parse_numbers(std::string_view option, std::string_view text,
                                 char separator, std::size_t count) {
    const std::string_view whole = text;
    std::vector<float> numbers;
    while (true) {
        std::size_t end = text.find(separator);
        std::string_view item = text.substr(0, end);
        float value = 0.f;
        auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (ec != std::errc() || ptr != item.data() + item.size() || item.empty())
            throw Error(option, str_cat("'", whole, "' is not ", count,
                                        " numbers separated by '", separator, "'"));
        numbers.push_back(value);
        if (end == std::string_view::npos) break;
        text.remove_prefix(end + 1);
    }
    if (numbers.size() != count)
        throw Error(option,
                    str_cat("expected ", count, " numbers, got ", numbers.size()));
    return numbers;
}

const SceneParameter* scene_parameter_of_flag(std::string_view flag) {
    for (const SceneParameter& p : scene_parameters())
        if (!p.flag.empty() && p.flag == flag) return &p;
    return nullptr;
}

void add_scene_override(nlohmann::json& patch, const SceneParameter& p,
                        const FlagValue& value) {
    nlohmann::json::json_pointer at = pointer_of(p.path);
    if (value.on) patch[at] = *value.on;
    if (value.number) patch[at] = *value.number;
    if (p.holds<std::vector<ClipPlane>>() && !value.texts.empty()) {
        nlohmann::json planes = nlohmann::json::array();
        for (const std::string& text : value.texts) {
            const std::vector<float> v = parse_numbers(p.flag, text, ',', 4);
            planes.push_back({{"normal", {v[0], v[1], v[2]}}, {"distance", v[3]}});
        }
        patch[at] = planes;
    }
    if (!value.text) return;
    if (p.holds<std::optional<CropBox>>()) {
        const std::vector<float> v = parse_numbers(p.flag, *value.text, ',', 6);
        patch[at] = {{"min", {v[0], v[2], v[4]}}, {"max", {v[1], v[3], v[5]}}};
    } else if (p.holds<Rgb>())
        patch[at] = parse_numbers(p.flag, *value.text, ',', 3);
    else if (p.holds<Rgba>())
        patch[at] = parse_numbers(p.flag, *value.text, ',', 4);
    else if (p.holds<int>())
        patch[at] = parse_integer(p.flag, *value.text);
    else
        patch[at] = *value.text;  // a name
}

void apply_flags_to_mode(Scene& scene, const nlohmann::json& patch,
                         bool transfer_function) {
    auto refuse = [&](std::string_view flag) {
        throw Error(flag, str_cat("not used by --mode ", to_string(scene.mode)));
    };
    for (const SceneParameter& p : scene_parameters())
        if (!p.flag.empty() && !p.modes.contains(scene.mode) &&
            patch.contains(pointer_of(p.path)))
            refuse(p.flag);
    if (!transfer_function) return;
    if (!kTransferFunctionFlagModes.contains(scene.mode)) refuse("--tf");
    scene.slicer.use_transfer_function |= scene.mode == RenderMode::Slicer;
    scene.mip.use_transfer_function |= scene.mode == RenderMode::Mip;
}

void add_size_override(nlohmann::json& patch, std::string_view size) {
    bool square = size.find('x') == std::string_view::npos;
    std::vector<float> wh = square ? parse_numbers("--size", size, 'x', 1)
                                   : parse_numbers("--size", size, 'x', 2);
    for (float v : wh)
        if (v != std::floor(v))
            throw Error("--size", str_cat("'", size, "' is not whole pixels"));
    patch[pointer_of("image.width")] = int(wh[0]);
    patch[pointer_of("image.height")] = int(wh[square ? 0 : 1]);
}

TransferFunction1D resolve_transfer_function(const std::string& name, ValueRange range) {
    for (std::string_view preset : transfer_function_preset_names())
        if (name == preset) return transfer_function_preset(name, range);
    if (name == kAutoTransferFunction)
        throw Error("--tf auto",
                    "needs the whole volume in memory (not with out-of-core or "
                    "distributed rendering)");
    return read_transfer_function_file(name);
}

TransferFunction1D resolve_transfer_function(const std::string& name,
                                             const Volume& volume) {
    if (name == kAutoTransferFunction)
        return boundary_transfer_function(analyze_boundaries(volume));
    return resolve_transfer_function(name, volume.range());
}

}  // namespace volvis
