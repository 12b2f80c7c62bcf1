// The status line, scene and screenshot files, and the Load and Raycaster panels.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>

#include "viewer_app.h"
#include "volvis/util/error.h"
#include "volvis/viewer/directory_listing.h"

namespace volvis::viewer {

namespace {

// A combo box over an enum whose values run 0..names.size()-1; true if changed.
template <typename Enum, std::size_t N>
bool enum_combo(const char* label, Enum& value, const char* const (&names)[N]) {
    int index = int(value);
    bool changed = ImGui::Combo(label, &index, names, int(N));
    if (changed) value = Enum(index);
    return changed;
}

void section(const char* title) {
    ImGui::Spacing();
    ImGui::Separator();
    ImGui::TextDisabled("%s", title);
}

const char* const kModeNames[] = {"Slicer", "MIP", "Compositing", "Isosurface", "2D TF"};
const char* const kInterpolationNames[] = {"Nearest", "Tri-linear", "Tri-cubic"};
const char* const kShadingNames[] = {"None", "Phong", "Gooch"};
const char* const kVoxelTypeNames[] = {"uint8", "uint16", "int16", "float32"};
const char* const kBuiltins[] = {"builtin:marschner-lobb", "builtin:sphere",
                                 "builtin:shepp-logan", "builtin:ct-like"};

}  // namespace

void ViewerApp::draw_status_and_files() {
    double fps = double(shown_times_.size());
    if (shown_level_ >= 0)
        ImGui::Text(
            "Render %.1f ms  %dx%d  %s  %.0f frames/s", shown_ms_, shown_width_,
            shown_height_,
            scheduler_.refined()
                ? "full quality"
                : (shown_level_ == scheduler_.finest() ? "stale" : "coarse, refining"),
            fps);
    else
        ImGui::TextUnformatted(loader_.loading() ? "Loading..." : "No image yet");
    ImGui::SetNextItemWidth(230.f);
    ImGui::InputText("##scene", &scene_path_);
    ImGui::SameLine();
    if (ImGui::Button("Save scene")) save_scene_file();
    ImGui::SameLine();
    if (ImGui::Button("Load scene")) load_scene_file(scene_path_);
    ImGui::SetNextItemWidth(230.f);
    ImGui::InputText("##screenshot", &screenshot_path_);
    ImGui::SameLine();
    if (ImGui::Button("Save screenshot")) screenshot_requested_ = true;
    if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
    ImGui::Separator();
}

void ViewerApp::draw_load_panel() {
    if (loader_.open()) {
        const Volume& v = loader_.open()->frames->volume();
        ImGui::Text("Name     %s", loader_.open()->name.c_str());
        ImGui::Text("Dims     %d x %d x %d", v.dims().x, v.dims().y, v.dims().z);
        ImGui::Text("Spacing  %g : %g : %g", v.spacing().x, v.spacing().y, v.spacing().z);
        ImGui::Text("Type     %s", std::string(to_string(v.type())).c_str());
        ImGui::Text("Range    %g .. %g", v.range().min, v.range().max);
    }
    if (loader_.loading()) ImGui::Text("Loading %s ...", loader_.loading_name().c_str());
    ImGui::Separator();
    ImGui::TextUnformatted("Open a file (or drop one on the window)");
    draw_file_browser();
    ImGui::SetNextItemWidth(-70.f);
    ImGui::InputText("##path", &open_path_);
    ImGui::SameLine();
    bool open = ImGui::Button("Open");
    ImGui::Checkbox("Headerless data (raw file or slice stack)", &open_headerless_);
    if (open_headerless_) {
        if (!open_options_.raw) open_options_.raw = io::RawLayout{};
        io::RawLayout& raw = *open_options_.raw;
        ImGui::InputInt3("dims (z 0: all slices)", &raw.dims.x);
        enum_combo("voxel type", raw.type, kVoxelTypeNames);
        int big = raw.byte_order == io::ByteOrder::Big;
        ImGui::Combo("byte order", &big, "little\0big\0");
        raw.byte_order = big ? io::ByteOrder::Big : io::ByteOrder::Little;
        ImGui::InputFloat3("spacing", &raw.spacing.x);
        ImGui::Checkbox("numbered slice stack", &open_options_.slice_stack);
    }
    if (open && !open_path_.empty()) {
        io::ReadOptions options = open_options_;
        if (!open_headerless_) options.raw.reset(), options.slice_stack = false;
        loader_.start(open_path_, options);
    }
    ImGui::Separator();
    ImGui::TextUnformatted("Built-in volumes");
    for (const char* name : kBuiltins)
        if (ImGui::Selectable(name)) loader_.start(name, {});
}

void ViewerApp::draw_file_browser() {
    namespace fs = std::filesystem;
    ImGui::TextWrapped("%s", browser_folder_.c_str());
    std::vector<DirectoryEntry> entries;
    try {
        entries = list_directory(browser_folder_);
    } catch (const Error& e) {
        ImGui::TextWrapped("%s", e.what());
    }
    ImGui::BeginChild("files", ImVec2(0.f, 180.f), true);
    std::optional<fs::path> enter;
    for (const DirectoryEntry& entry : entries) {
        fs::path path = fs::path(browser_folder_) / entry.name;
        std::string label = entry.folder ? entry.name + "/" : entry.name;
        if (ImGui::Selectable(label.c_str(), path.string() == open_path_,
                              ImGuiSelectableFlags_AllowDoubleClick)) {
            if (entry.folder && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
                enter = path;
            else
                open_path_ = path.string();
        }
    }
    ImGui::EndChild();
    if (enter) browser_folder_ = enter->lexically_normal().string();
}

void ViewerApp::draw_raycaster_panel() {
    if (!loader_.open()) return;
    Scene& s = scene_;
    ValueRange range = value_range();
    enum_combo("mode", s.mode, kModeNames);

    section("Sampling");
    enum_combo("interpolation", s.sampling.interpolation, kInterpolationNames);
    if (s.sampling.interpolation == Interpolation::Cubic) {
        ImGui::SliderFloat("cubic a", &s.sampling.cubic_a, -1.f, 0.f);
        ImGui::Checkbox("tri-cubic gradients", &s.sampling.cubic_gradient);
    } else {
        s.sampling.cubic_gradient = false;
    }
    ImGui::SliderFloat("step (voxels)", &s.sampling.step, 0.1f, 8.f, "%.2f",
                       ImGuiSliderFlags_Logarithmic);
    ImGui::SliderFloat("early termination", &s.sampling.early_termination, 0.05f, 1.f);
    ImGui::Checkbox("jitter", &s.sampling.jitter);
    if (s.mode == RenderMode::Slicer)
        ImGui::Checkbox("slicer uses the transfer function",
                        &s.slicer.use_transfer_function);
    if (s.mode == RenderMode::Mip)
        ImGui::Checkbox("MIP uses the transfer function", &s.mip.use_transfer_function);

    section("Isosurface");
    float iso = s.iso.value.value_or(0.5f * (range.min + range.max));
    if (ImGui::SliderFloat("iso value", &iso, range.min, range.max)) s.iso.value = iso;
    ImGui::ColorEdit3("iso colour", &s.iso.color.r);
    ImGui::SliderFloat("iso tolerance", &s.iso.tolerance, 0.001f, 1.f, "%.3f",
                       ImGuiSliderFlags_Logarithmic);

    section("Shading");
    ShadingSettings& sh = s.shading;
    enum_combo("shading", sh.model, kShadingNames);
    if (sh.model == ShadingModel::Phong) {
        ImGui::SliderFloat("ka", &sh.phong.ka, 0.f, 1.f);
        ImGui::SliderFloat("kd", &sh.phong.kd, 0.f, 1.f);
        ImGui::SliderFloat("ks", &sh.phong.ks, 0.f, 1.f);
        ImGui::SliderFloat("shininess", &sh.phong.shininess, 1.f, 1000.f, "%.0f",
                           ImGuiSliderFlags_Logarithmic);
    } else if (sh.model == ShadingModel::Gooch) {
        ImGui::SliderFloat("b (blue)", &sh.gooch.b, 0.f, 1.f);
        ImGui::SliderFloat("y (yellow)", &sh.gooch.y, 0.f, 1.f);
        ImGui::SliderFloat("alpha", &sh.gooch.alpha, 0.f, 1.f);
        ImGui::SliderFloat("beta", &sh.gooch.beta, 0.f, 1.f);
    }
    ImGui::Checkbox("boundary enhancement", &sh.boundary.enabled);
    if (sh.boundary.enabled) {
        ImGui::SliderFloat("k_gc", &sh.boundary.k_gc, 0.f, 10.f);
        ImGui::SliderFloat("k_gs", &sh.boundary.k_gs, 0.f, 10.f);
        ImGui::SliderFloat("k_ge", &sh.boundary.k_ge, 0.f, 100.f, "%.2f",
                           ImGuiSliderFlags_Logarithmic);
    }
    ImGui::Checkbox("silhouette enhancement", &sh.silhouette.enabled);
    if (sh.silhouette.enabled) {
        ImGui::SliderFloat("k_sc", &sh.silhouette.k_sc, 0.f, 10.f);
        ImGui::SliderFloat("k_ss", &sh.silhouette.k_ss, 0.f, 10.f);
        ImGui::SliderFloat("k_se", &sh.silhouette.k_se, 0.f, 100.f, "%.2f",
                           ImGuiSliderFlags_Logarithmic);
    }

    section("View");
    int perspective = s.view.projection == Projection::Perspective;
    bool projection_changed = ImGui::RadioButton("orthographic", &perspective, 0);
    ImGui::SameLine();
    projection_changed |= ImGui::RadioButton("perspective", &perspective, 1);
    if (projection_changed)
        trackball_->set_projection(perspective ? Projection::Perspective
                                               : Projection::Orthographic);
    if (s.view.projection == Projection::Perspective) {
        float fov = s.view.field_of_view;
        if (ImGui::SliderFloat("field of view", &fov, 5.f, 120.f)) {
            ViewSettings view = trackball_->view();
            view.field_of_view = fov;
            trackball_.emplace(view, trackball_extent());
        }
    }
    ImGui::Text("zoom %.2f", s.view.zoom);
    ImGui::SameLine();
    if (ImGui::Button("Reset view")) trackball_->reset();
    ImGui::TextDisabled("left drag: rotate, right drag: pan, wheel: zoom");

    section("Image");
    int size[2] = {s.image.width, s.image.height};
    if (ImGui::InputInt2("resolution", size, ImGuiInputTextFlags_EnterReturnsTrue)) {
        s.image.width = std::clamp(size[0], 16, 4096);
        s.image.height = std::clamp(size[1], 16, 4096);
    }
    ImGui::ColorEdit4("background", &s.image.background.r);
}

}  // namespace volvis::viewer
