// The render options that override a scene: the flags of `volvis render` that the table of
// scene parameters gives (scene_parameters.h), plus --size for the image's width and height
// together. The command line and the Python module's render() both turn what they are
// given into one JSON patch here, so that it is checked by exactly the rules of scene files
// and its text is read alike.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/scene/scene_parameters.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/volume/volume.h"

namespace volvis {

// The parameter whose flag is `flag` ("--step"), or nullptr if no parameter has it.
const SceneParameter* scene_parameter_of_flag(std::string_view flag);

// What one flag was given, if anything: a number (number fields), a switch (true on the
// command line, either from Python), text (names, whole numbers, colours as "r,g,b", the
// crop box as "x0,x1,y0,y1,z0,z1") or, for a flag given once per element (--clip-plane
// "nx,ny,nz,d"), the text of each.
struct FlagValue {
    std::optional<float> number;
    std::optional<bool> on;
    std::optional<std::string> text;
    std::vector<std::string> texts;
};

// Sets the parameter's entry of `patch` (for scene_from_json) to what `value` gives;
// nothing when it gives nothing. Throws Error naming the flag for a malformed colour
// ("--iso-color: expected 3 numbers, got 2").
void add_scene_override(nlohmann::json& patch, const SceneParameter& parameter,
                        const FlagValue& value);
// --size: "N" (square) or "WxH", whole pixels; sets image.width and image.height. Throws
// Error naming --size otherwise.
void add_size_override(nlohmann::json& patch, std::string_view size);

// The modes that use --tf: the slicer and MIP, whose colours it turns to the transfer
// function's, compositing and path tracing.
inline constexpr ModeSet kTransferFunctionFlagModes{
    RenderMode::Slicer, RenderMode::Mip, RenderMode::Composite, RenderMode::PathTrace};

// Checks the flags given, the entries of `patch` and --tf where `transfer_function` is
// set, against the mode of `scene` (the scene with the patch applied): throws Error
// naming the first flag the mode does not read and the mode ("--iso: not used by --mode
// mip"). A --tf given to the slicer or MIP turns on their use of the transfer function.
void apply_flags_to_mode(Scene& scene, const nlohmann::json& patch,
                         bool transfer_function);

// `count` numbers separated by `separator`; throws Error naming `option` otherwise.
std::vector<float> parse_numbers(std::string_view option, std::string_view text,
                                 char separator, std::size_t count);

// --tf auto: the opacity that picks the boundaries between the volume's materials
// (boundary_transfer_function.h).
inline constexpr std::string_view kAutoTransferFunction = "auto";

// --tf: a preset (transfer_function_preset_names()) laid over `range` (the volume's), or
// a JSON file of control points (read_transfer_function_file). "auto" needs the voxels:
// throws Error here.
TransferFunction1D resolve_transfer_function(const std::string& name, ValueRange range);
// The same, and "auto" for `volume`.
TransferFunction1D resolve_transfer_function(const std::string& name,
                                             const Volume& volume);

}  // namespace volvis
