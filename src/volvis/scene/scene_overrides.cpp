#include "volvis/scene/scene_overrides.h"

#include <charconv>
#include <cmath>

#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"

namespace volvis {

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

nlohmann::json scene_overrides(const SceneOverrides& a) {
    nlohmann::json patch = nlohmann::json::object();
    if (a.mode) patch["mode"] = *a.mode;
    if (a.interpolation) patch["sampling"]["interpolation"] = *a.interpolation;
    if (a.step) patch["sampling"]["step"] = *a.step;
    if (a.jitter) patch["sampling"]["jitter"] = true;
    if (a.early_termination)
        patch["sampling"]["early_termination"] = *a.early_termination;
    if (a.projection) patch["view"]["projection"] = *a.projection;
    if (a.azimuth) patch["view"]["azimuth"] = *a.azimuth;
    if (a.elevation) patch["view"]["elevation"] = *a.elevation;
    if (a.roll) patch["view"]["roll"] = *a.roll;
    if (a.zoom) patch["view"]["zoom"] = *a.zoom;
    if (a.field_of_view) patch["view"]["field_of_view"] = *a.field_of_view;
    if (a.iso) patch["iso"]["value"] = *a.iso;
    if (a.iso_color)
        patch["iso"]["color"] = parse_numbers("--iso-color", *a.iso_color, ',', 3);
    if (a.shading) patch["shading"]["model"] = *a.shading;
    if (a.boundary) patch["shading"]["boundary"]["enabled"] = true;
    if (a.silhouette) patch["shading"]["silhouette"]["enabled"] = true;
    if (a.size) {
        bool square = a.size->find('x') == std::string::npos;
        std::vector<float> wh = square ? parse_numbers("--size", *a.size, 'x', 1)
                                       : parse_numbers("--size", *a.size, 'x', 2);
        for (float v : wh)
            if (v != std::floor(v))
                throw Error("--size", str_cat("'", *a.size, "' is not whole pixels"));
        patch["image"]["width"] = int(wh[0]);
        patch["image"]["height"] = int(wh[square ? 0 : 1]);
    }
    return patch;
}

TransferFunction1D resolve_transfer_function(const std::string& name,
                                             const Volume& volume) {
    for (std::string_view preset : transfer_function_preset_names())
        if (name == preset) return transfer_function_preset(name, volume.range());
    return read_transfer_function_file(name);
}

}  // namespace volvis
