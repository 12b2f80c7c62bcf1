// ImGui controls for the parameters of the table in volvis/scene/scene_parameters.h: the
// slider's range, scale and format come from the table, and each control has a tooltip with
// the parameter's help, what it accepts and its default, which a right click restores.
#pragma once

#include <imgui.h>

#include <string>

#include "volvis/scene/scene_parameters.h"

namespace volvis::viewer {

// After the control of `p`: the tooltip, and the default on a right click. True if the
// click restored it.
template <typename Root, typename T>
bool explain_and_reset(const Parameter<Root>& p, T& value) {
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s\n%s, default %s\nright click: the default",
                          std::string(p.help).c_str(), accepted_values(p).c_str(),
                          default_text(p).c_str());
    if (!ImGui::IsItemClicked(ImGuiMouseButton_Right)) return false;
    value = p.template default_value<T>();
    return true;
}

// A slider for the float `value` of `p`. Typed values are clamped to the slider's range,
// which lies within the valid one. True if changed.
template <typename Root>
bool parameter_slider(const char* label, const Parameter<Root>& p, float& value) {
    ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
    if (p.slider.logarithmic) flags |= ImGuiSliderFlags_Logarithmic;
    bool changed = ImGui::SliderFloat(label, &value, p.slider.min, p.slider.max,
                                      p.slider.format, flags);
    return explain_and_reset(p, value) || changed;
}

inline bool parameter_slider(const char* label, Scene& scene, std::string_view path) {
    const SceneParameter& p = scene_parameter(path);
    return parameter_slider(label, p, p.get<float>(scene));
}

inline bool parameter_checkbox(const char* label, Scene& scene, std::string_view path) {
    const SceneParameter& p = scene_parameter(path);
    bool& value = p.get<bool>(scene);
    bool changed = ImGui::Checkbox(label, &value);
    return explain_and_reset(p, value) || changed;
}

}  // namespace volvis::viewer
