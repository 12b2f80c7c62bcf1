// The presets of the Transfer function panels' preset boxes, and the name of the preset a
// function is. Presets are made for the volume open: the named 1D presets are fitted to
// its value range, and the data-driven ones come from its histograms, computed once when
// it is opened (loaded_volume.h). A function is a preset if it equals that preset made for
// the volume; anything else (a preset edited, a function read from a scene) is "custom".
#pragma once

#include <string>
#include <vector>

#include "volvis/scene/scene.h"
#include "volvis/transfer/default_transfer_function.h"
#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/transfer/transfer_function_2d.h"

namespace volvis::viewer {

inline constexpr const char* kCustomPreset = "custom";
// The data-driven presets: what the volume opens with, and the boundaries that the
// Kindlmann-Durkin analysis picks (boundary_transfer_function.h).
inline constexpr const char* kDefaultPreset = "default";
inline constexpr const char* kBoundariesPreset = "boundaries";

template <typename Function>
struct NamedPreset {
    std::string name;
    Function function;
};

// The data-driven functions of one volume.
struct DataDrivenPresets {
    DefaultTransferFunctions defaults;
    TransferFunction1D boundaries;
    TransferFunction2D boundaries_2d;
};
DataDrivenPresets data_driven_presets(const Volume& volume);

// `scene` with the transfer functions and isovalue it leaves unset taken from the
// defaults of `presets` (resolve_scene() fills in the rest): what the viewer opens a
// volume or a scene with.
Scene with_data_driven_defaults(Scene scene, const DataDrivenPresets& presets);

// The 1D box: "default", "boundaries", then transfer_function_preset_names() fitted to
// `range`. The 2D box: "default", then "boundaries" where the analysis found any.
std::vector<NamedPreset<TransferFunction1D>> transfer_function_presets(
    const DataDrivenPresets& presets, ValueRange range);
std::vector<NamedPreset<TransferFunction2D>> transfer_function_2d_presets(
    const DataDrivenPresets& presets);

// The name of the first preset that `function` equals, else kCustomPreset.
template <typename Function>
std::string active_preset(const Function& function,
                          const std::vector<NamedPreset<Function>>& presets) {
    for (const NamedPreset<Function>& preset : presets)
        if (preset.function == function) return preset.name;
    return kCustomPreset;
}

}  // namespace volvis::viewer
