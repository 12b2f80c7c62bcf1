#include "volvis/viewer/active_preset.h"

#include "volvis/transfer/boundary_transfer_function.h"

namespace volvis::viewer {

DataDrivenPresets data_driven_presets(const Volume& volume) {
    const BoundaryAnalysis boundaries = analyze_boundaries(volume);
    return {default_transfer_functions(volume), boundary_transfer_function(boundaries),
            boundary_transfer_function_2d(boundaries)};
}

Scene with_data_driven_defaults(Scene scene, const DataDrivenPresets& presets) {
    if (scene.transfer_function.empty())
        scene.transfer_function = presets.defaults.transfer_function;
    if (scene.transfer_function_2d.empty())
        scene.transfer_function_2d = presets.defaults.transfer_function_2d;
    if (!scene.iso.value) scene.iso.value = presets.defaults.isovalue;
    return scene;
}

std::vector<NamedPreset<TransferFunction1D>> transfer_function_presets(
    const DataDrivenPresets& presets, ValueRange range) {
    std::vector<NamedPreset<TransferFunction1D>> list{
        {kDefaultPreset, presets.defaults.transfer_function},
        {kBoundariesPreset, presets.boundaries}};
    for (std::string_view name : transfer_function_preset_names())
        list.push_back({std::string(name), transfer_function_preset(name, range)});
    return list;
}

std::vector<NamedPreset<TransferFunction2D>> transfer_function_2d_presets(
    const DataDrivenPresets& presets) {
    std::vector<NamedPreset<TransferFunction2D>> list{
        {kDefaultPreset, presets.defaults.transfer_function_2d}};
    if (!presets.boundaries_2d.empty())
        list.push_back({kBoundariesPreset, presets.boundaries_2d});
    return list;
}

}  // namespace volvis::viewer
