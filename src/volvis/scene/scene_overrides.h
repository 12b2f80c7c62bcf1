// The render options that override a scene, as `volvis render` takes them on its command
// line and the Python module's render() as keyword arguments: each one given becomes one
// entry of a JSON patch, so that they are validated by exactly the rules that apply to
// scene files.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/volume.h"

namespace volvis {

struct SceneOverrides {
    std::optional<std::string> mode, interpolation,
        size,  // "N" (square) or "WxH"
        projection, shading,
        iso_color;  // "r,g,b"
    std::optional<float> azimuth, elevation, roll, zoom, field_of_view, step, iso,
        early_termination;
    // true turns the setting on; false leaves the scene's as it is.
    bool boundary = false, silhouette = false, jitter = false;
};

// The patch for scene_from_json(patch, scene). Throws Error naming the option for a
// malformed size or colour ("--size: '12x' is not 2 numbers separated by 'x'").
nlohmann::json scene_overrides(const SceneOverrides& overrides);

// `count` numbers separated by `separator`; throws Error naming `option` otherwise.
std::vector<float> parse_numbers(std::string_view option, std::string_view text,
                                 char separator, std::size_t count);

// --tf: a preset (transfer_function_preset_names()) laid over the volume's range, or a
// JSON file of control points (read_transfer_function_file).
TransferFunction1D resolve_transfer_function(const std::string& name,
                                             const Volume& volume);

}  // namespace volvis
