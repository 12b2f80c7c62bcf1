// The status line, scene and screenshot files, and the Load and Raycaster panels.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>

#include "parameter_controls.h"
#include "viewer_app.h"
#include "volvis/scene/resolve_scene.h"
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

// A combo box for an enum parameter of the scene, with the tooltip of parameter_controls.h.
template <typename Enum, std::size_t N>
bool parameter_combo(const char* label, Scene& scene, std::string_view path,
                     const char* const (&names)[N]) {
    const SceneParameter& p = scene_parameter(path);
    Enum& value = p.get<Enum>(scene);
    bool changed = enum_combo(label, value, names);
    return explain_and_reset(p, value) || changed;
}

const char* const kModeNames[] = {"Slicer",     "MIP",   "Compositing",
                                  "Isosurface", "2D TF", "Path tracing"};
const char* const kInterpolationNames[] = {"Nearest", "Tri-linear", "Tri-cubic"};
const char* const kShadingNames[] = {"None", "Phong", "Gooch"};
const char* const kVoxelTypeNames[] = {"uint8", "uint16", "int16", "float32"};
const char* const kBuiltins[] = {"builtin:marschner-lobb", "builtin:sphere",
                                 "builtin:shepp-logan", "builtin:ct-like"};

}  // namespace

void ViewerApp::draw_edit_menu() {
    if (!ImGui::BeginMenuBar()) return;
    if (ImGui::BeginMenu("Edit")) {
        if (ImGui::MenuItem("Undo", "Ctrl+Z", false, history_.can_undo())) undo();
        if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, history_.can_redo())) redo();
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        ImGui::MenuItem("Four-up layout (slices)", nullptr, &four_up_);
        ImGui::EndMenu();
    }
    ImGui::EndMenuBar();
}

void ViewerApp::draw_status_and_files() {
    if (shown_level_ >= 0)
        ImGui::Text(
            "Render %.1f ms  %dx%d  %s  %s", shown_ms_, shown_width_, shown_height_,
            scheduler_.refined()
                ? "full quality"
                : (shown_level_ == scheduler_.finest() ? "stale" : "coarse, refining"),
            frame_rate_.label(now()).c_str());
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
    ImGui::BeginDisabled(!history_.can_undo());
    if (ImGui::Button("Undo")) undo();
    ImGui::EndDisabled();
    record_region("undo");
    ImGui::SameLine();
    ImGui::BeginDisabled(!history_.can_redo());
    if (ImGui::Button("Redo")) redo();
    ImGui::EndDisabled();
    record_region("redo");
    ImGui::SameLine();
    ImGui::Checkbox("four-up", &four_up_);
    if (!message_.empty()) ImGui::TextWrapped("%s", message_.c_str());
    draw_error_banner();
    ImGui::Separator();
}

void ViewerApp::draw_error_banner() {
    if (error_.empty()) return;
    // ImGui 1.86 has no auto-sized child windows: the text and button are drawn first (on
    // the upper channel) and the red background under them once their size is known.
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->ChannelsSplit(2);
    draw->ChannelsSetCurrent(1);
    ImGui::BeginGroup();
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 255, 255, 255));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
    bool dismiss = ImGui::Button("Dismiss");
    record_region("dismiss");
    ImGui::EndGroup();
    ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    lo.x -= 4.f, lo.y -= 3.f;
    hi.x = lo.x + ImGui::GetContentRegionAvail().x + 8.f, hi.y += 3.f;
    regions_["error"] = {lo.x, lo.y, hi.x, hi.y};
    draw->ChannelsSetCurrent(0);
    draw->AddRectFilled(lo, hi, IM_COL32(170, 25, 25, 255), 3.f);
    draw->ChannelsMerge();
    if (dismiss) error_.clear();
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
        ImGui::InputInt3("dims", &raw.dims.x);
        ImGui::SameLine();
        ImGui::TextDisabled("(?)");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("z 0: all the slices of a stack");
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
    parameter_combo<RenderMode>("mode", s, "mode", kModeNames);

    section("Sampling");
    parameter_combo<Interpolation>("interpolation", s, "sampling.interpolation",
                                   kInterpolationNames);
    if (s.sampling.interpolation == Interpolation::Cubic) {
        parameter_slider("cubic a", s, "sampling.cubic_a");
        parameter_checkbox("tri-cubic gradients", s, "sampling.cubic_gradient");
    } else {
        s.sampling.cubic_gradient = false;
    }
    parameter_slider("step (voxels)", s, "sampling.step");
    parameter_slider("early termination", s, "sampling.early_termination");
    parameter_checkbox("jitter", s, "sampling.jitter");
    if (s.mode == RenderMode::Composite)
        parameter_checkbox("pre-integration", s, "sampling.preintegration");
    if (s.mode == RenderMode::Slicer)
        parameter_checkbox("slicer uses the transfer function", s,
                           "slicer.use_transfer_function");
    if (s.mode == RenderMode::Mip)
        parameter_checkbox("MIP uses the transfer function", s,
                           "mip.use_transfer_function");

    if (s.mode == RenderMode::PathTrace) {
        section("Path tracing");
        const SceneParameter& samples = scene_parameter("pathtrace.samples");
        if (ImGui::InputInt("samples per pixel", &s.pathtrace.samples))
            s.pathtrace.samples = std::clamp(s.pathtrace.samples, int(samples.bounds.lo),
                                             int(samples.bounds.hi));
        explain_and_reset(samples, s.pathtrace.samples);
        parameter_slider("anisotropy g", s, "pathtrace.anisotropy");
        parameter_slider("light intensity", s, "pathtrace.light_intensity");
        parameter_slider("environment", s, "pathtrace.environment_intensity");
        // Labels apart from the Shading section's sliders of the same light, which
        // ImGui would take for the same control.
        parameter_slider("key light azimuth", s, "shading.light.azimuth");
        parameter_slider("key light elevation", s, "shading.light.elevation");
    }

    section("Isosurface");
    // Unset is the middle of the range; the slider's range is the volume's.
    const SceneParameter& iso_value = scene_parameter("iso.value");
    float iso = s.iso.value.value_or(0.5f * (range.min + range.max));
    if (ImGui::SliderFloat("iso value", &iso, range.min, range.max,
                           iso_value.slider.format, ImGuiSliderFlags_AlwaysClamp))
        s.iso.value = iso;
    explain_and_reset(iso_value, s.iso.value);
    ImGui::ColorEdit3("iso colour", &s.iso.color.r);
    parameter_slider("iso tolerance", s, "iso.tolerance");

    section("Shading");
    ShadingSettings& sh = s.shading;
    parameter_combo<ShadingModel>("shading", s, "shading.model", kShadingNames);
    if (sh.model != ShadingModel::None || sh.shadows.enabled) {
        parameter_slider("light azimuth", s, "shading.light.azimuth");
        parameter_slider("light elevation", s, "shading.light.elevation");
    }
    if (sh.model == ShadingModel::Phong) {
        parameter_slider("ka", s, "shading.phong.ka");
        parameter_slider("kd", s, "shading.phong.kd");
        parameter_slider("ks", s, "shading.phong.ks");
        parameter_slider("shininess", s, "shading.phong.shininess");
    } else if (sh.model == ShadingModel::Gooch) {
        parameter_slider("b (blue)", s, "shading.gooch.b");
        parameter_slider("y (yellow)", s, "shading.gooch.y");
        parameter_slider("alpha", s, "shading.gooch.alpha");
        parameter_slider("beta", s, "shading.gooch.beta");
    }
    parameter_checkbox("boundary enhancement", s, "shading.boundary.enabled");
    if (sh.boundary.enabled) {
        parameter_slider("k_gc", s, "shading.boundary.k_gc");
        parameter_slider("k_gs", s, "shading.boundary.k_gs");
        parameter_slider("k_ge", s, "shading.boundary.k_ge");
    }
    parameter_checkbox("silhouette enhancement", s, "shading.silhouette.enabled");
    if (sh.silhouette.enabled) {
        parameter_slider("k_sc", s, "shading.silhouette.k_sc");
        parameter_slider("k_ss", s, "shading.silhouette.k_ss");
        parameter_slider("k_se", s, "shading.silhouette.k_se");
    }
    parameter_checkbox("shadows", s, "shading.shadows.enabled");
    if (sh.shadows.enabled) {
        parameter_slider("shadow strength", s, "shading.shadows.strength");
        parameter_slider("light distance", s, "shading.light.distance");
    }
    parameter_slider("ambient occlusion", s, "shading.ambient_occlusion.strength");
    if (sh.ambient_occlusion.strength > 0.f)
        parameter_slider("occlusion radius", s, "shading.ambient_occlusion.radius");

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
        if (parameter_slider("field of view", scene_parameter("view.field_of_view"),
                             fov)) {
            ViewSettings view = trackball_->view();
            view.field_of_view = fov;
            trackball_.emplace(view, trackball_extent());
        }
    }
    ImGui::Text("zoom %.2f", s.view.zoom);
    ImGui::SameLine();
    // The opening view as the volume opened with it: anatomical (and mirrored for a
    // left-handed frame) for a volume in a patient's frame.
    if (ImGui::Button("Reset view"))
        trackball_->reset(loader_.open() ? resolve_view(loader_.open()->view,
                                                        loader_.open()->frames->volume())
                                         : ViewSettings{});
    ImGui::TextDisabled("left drag: rotate, right drag: pan, wheel: zoom");

    section("Image");
    ImGui::Checkbox("resolution follows the view", &image_follows_view_);
    int size[2] = {s.image.width, s.image.height};
    if (ImGui::InputInt2("resolution", size, ImGuiInputTextFlags_EnterReturnsTrue)) {
        image_follows_view_ = false;
        const Slider& width = scene_parameter("image.width").slider;
        const Slider& height = scene_parameter("image.height").slider;
        s.image.width = std::clamp(size[0], int(width.min), int(width.max));
        s.image.height = std::clamp(size[1], int(height.min), int(height.max));
    }
    ImGui::ColorEdit4("background", &s.image.background.r);
}

}  // namespace volvis::viewer
