// The Clip panel: the crop box (a range per axis; its faces can also be dragged on the 3D
// view) and up to six clipping planes, which render() applies in every mode.
#include <imgui.h>

#include <algorithm>

#include "viewer_app.h"

namespace volvis::viewer {

void ViewerApp::draw_clip_panel() {
    if (!loader_.open()) return;
    ClipSettings& clip = scene_.clip;
    Vec3f extent = trackball_extent();

    ImGui::TextDisabled("Crop box (world units)");
    bool crop = clip.crop.has_value();
    if (ImGui::Checkbox("crop box", &crop))
        clip.crop = crop ? std::optional<CropBox>(CropBox{{0.f, 0.f, 0.f}, extent})
                         : std::nullopt;
    record_region("crop_box");
    if (clip.crop) {
        const char* labels[3] = {"x range", "y range", "z range"};
        for (int a = 0; a < 3; ++a) {
            float lo = clip.crop->min[a], hi = clip.crop->max[a];
            float gap = kMinCropShare * extent[a];
            if (ImGui::DragFloatRange2(labels[a], &lo, &hi, extent[a] / 300.f, 0.f,
                                       extent[a], "%.1f", "%.1f",
                                       ImGuiSliderFlags_AlwaysClamp) &&
                hi - lo >= gap)
                clip.crop->min[a] = lo, clip.crop->max[a] = hi;
        }
        ImGui::Checkbox("handles on the view (drag a face)", &show_crop_handles_);
        if (ImGui::Button("Whole volume")) clip.crop = CropBox{{0.f, 0.f, 0.f}, extent};
    }

    ImGui::Spacing();
    ImGui::Separator();
    ImGui::TextDisabled("Clipping planes: cut away n . x > d");
    float diagonal = length(extent);
    std::optional<std::size_t> removed;
    for (std::size_t i = 0; i < clip.planes.size(); ++i) {
        ClipPlane& plane = clip.planes[i];
        ImGui::PushID(int(i));
        ImGui::Text("plane %zu", i + 1);
        ImGui::SameLine();
        if (ImGui::SmallButton("Remove")) removed = i;
        Vec3f normal = plane.normal;
        // A normal of zero length cuts nothing defined: such an edit is not applied.
        if (ImGui::SliderFloat3("normal", &normal.x, -1.f, 1.f, "%.2f") &&
            length(normal) > 1e-3f)
            plane.normal = normal;
        ImGui::SliderFloat("d", &plane.distance, -diagonal, diagonal, "%.1f");
        if (ImGui::SmallButton("through the centre"))
            plane.distance = dot(plane.normal, extent * 0.5f);
        ImGui::PopID();
    }
    if (removed) clip.planes.erase(clip.planes.begin() + std::ptrdiff_t(*removed));
    if (clip.planes.size() < ClipSettings::kMaxPlanes) {
        if (ImGui::Button("Add plane"))
            clip.planes.push_back({{1.f, 0.f, 0.f}, 0.5f * extent.x});
        record_region("add_plane");
    }
    ImGui::Checkbox("flat cut faces (shaded with the plane's normal)", &clip.flat_faces);
}

}  // namespace volvis::viewer
