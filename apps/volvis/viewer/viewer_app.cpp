#include "viewer_app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "volvis/io/png.h"
#include "volvis/render/renderer.h"
#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"
#include "volvis/util/same_file.h"

namespace volvis::viewer {

namespace {

constexpr float kSidebarWidth = 430.f;
constexpr double kFramePeriod = 1.0 / 60.0;  // the pace of scripted runs
constexpr double kScriptTimeout = 300.0;     // seconds a scripted run may take at most

bool has_image_size(const Scene& scene) {
    return scene.image.width > 0 && scene.image.height > 0;
}

}  // namespace

void run_viewer(const ViewerOptions& options) { ViewerApp(options).run(); }

ViewerApp::ViewerApp(const ViewerOptions& options)
    : options_(options),
      start_scene_(options.scene_file.empty()
                       ? std::nullopt
                       : std::optional<Scene>(read_scene_file(options.scene_file))),
      window_(options.window_width, options.window_height, "VolVis"),
      worker_(0, [] { GuiWindow::wake(); }),
      panel_request_(options.panel),
      browser_folder_(std::filesystem::current_path().string()),
      open_options_(options.read_options),
      open_headerless_(options.read_options.raw.has_value()) {
    if (!options.replay.empty()) player_ = InputPlayer(read_input_script(options.replay));
    if (!options.scene_file.empty()) scene_path_ = options.scene_file;
    four_up_ = options.four_up;
    loader_.start(options.volume, options.read_options);
}

double ViewerApp::now() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

ValueRange ViewerApp::value_range() const {
    return loader_.open() ? loader_.open()->frames->volume().range()
                          : ValueRange{0.f, 1.f};
}

Vec3f ViewerApp::trackball_extent() const { return loader_.open()->world_extent; }

Camera ViewerApp::view_camera() const {
    return Camera(scene_.view, trackball_extent(), scene_.image.width,
                  scene_.image.height);
}

ImagePoint ViewerApp::to_image(float screen_x, float screen_y) const {
    return {
        (screen_x - image_rect_.x0) * float(scene_.image.width) / image_rect_.width() -
            0.5f,
        (screen_y - image_rect_.y0) * float(scene_.image.height) / image_rect_.height() -
            0.5f};
}

ImVec2 ViewerApp::to_screen(ImagePoint pixel) const {
    return {image_rect_.x0 +
                (pixel.x + 0.5f) * image_rect_.width() / float(scene_.image.width),
            image_rect_.y0 +
                (pixel.y + 0.5f) * image_rect_.height() / float(scene_.image.height)};
}

void ViewerApp::reset_trackball(const ViewSettings& view) {
    trackball_.emplace(view, trackball_extent());
    trackball_view_ = trackball_->view();
    // A look-at camera stays as given; an orbit becomes the trackball's look-at view.
    scene_.view = view.look_at ? view : trackball_view_;
}

void ViewerApp::install_scene(const Scene& scene) {
    scene_ = resolve_scene(with_data_driven_defaults(scene, loader_.open()->presets),
                           loader_.open()->frames->volume());
    const Volume& volume = loader_.open()->frames->volume();
    reset_trackball(scene_.view);
    tf_editor_ = ControlPointEditor();
    tf2d_editor_.emplace(volume.range(), loader_.open()->joint_histogram.max_gradient());
    // The first widget selected, so that its controls show.
    if (!scene_.transfer_function_2d.widgets().empty()) tf2d_editor_->select(0);
    // A new volume or scene always renders afresh, even if the scene compares equal.
    scheduler_.changed(now(), false, full_quality_frames(scene_));
    scheduled_scene_ = scene_;
    // The slices stay turned as this camera, however the view turns later.
    Camera camera(scene_.view, trackball_extent(), 1, 1);
    for (SliceDisplay& slice : slices_)
        slice.orientation = slice_orientation(slice.axis, camera);
    history_.reset(scene_for_history());
}

void ViewerApp::load_scene_file(const std::string& path) {
    if (!loader_.open()) {  // a scene is resolved against the volume
        error_ = str_cat("Open a volume before loading the scene ", path);
        return;
    }
    try {
        Scene scene = read_scene_file(path);
        image_follows_view_ = !has_image_size(scene);
        install_scene(scene);
        message_ = str_cat("Loaded scene ", path);
    } catch (const Error& e) {
        error_ = e.what();
    }
}

void ViewerApp::open_dropped_file(const std::string& path) {
    dropped_.push_back(path);
    if (path.ends_with(".json"))
        load_scene_file(path);
    else if (!loader_.start(path, {}))  // a dropped file names its own format
        message_ = str_cat("Still opening ", loader_.loading_name());
}

void ViewerApp::receive_volume() {
    VolumeLoader::Outcome outcome = loader_.poll();
    if (outcome == VolumeLoader::Outcome::None) return;
    if (outcome == VolumeLoader::Outcome::Failed) {
        error_ = loader_.error();
        // The volume open stays; a script with none cannot go on.
        if (options_.scripted() && !loader_.open()) throw Error(loader_.error());
        return;
    }
    if (options_.log_frames) {
        const Vec3i dims = loader_.open()->frames->volume().dims();
        std::printf("volume %.1f ms: %dx%dx%d%s\n", now() * 1e3, dims.x, dims.y, dims.z,
                    loader_.open()->full_resolution ? "" : ", a preview level");
    }
    if (outcome == VolumeLoader::Outcome::Refined) {
        // The same scene, rendered afresh from the full resolution.
        const Volume& volume = loader_.open()->frames->volume();
        message_ = str_cat("Loaded ", loader_.open()->name, " at ", volume.dims().x,
                           " x ", volume.dims().y, " x ", volume.dims().z);
        scheduler_.changed(now(), false, full_quality_frames(scene_));
        slice_frames_ =
            std::make_unique<FrameCache>(loader_.open()->frames->shared_volume());
        for (SliceDisplay& slice : slices_) slice.rendered.reset();
        return;
    }
    // What depends on the volume (image size, transfer functions, iso value, view) is
    // reset; the rest of the scene stays as the user set it.
    Scene scene = scene_;
    scene.image.width = scene.image.height = 0;
    scene.transfer_function = {};
    scene.transfer_function_2d = {};
    scene.iso.value.reset();
    scene.view = loader_.open()->view;
    scene.view.projection = scene_.view.projection;
    if (first_volume_ && start_scene_) scene = *start_scene_;
    first_volume_ = false;
    image_follows_view_ = !has_image_size(scene);
    install_scene(scene);
    message_ = str_cat("Opened ", loader_.open()->name);
    if (!loader_.open()->full_resolution) {
        const Volume& volume = loader_.open()->frames->volume();
        message_ = str_cat("Opened ", loader_.open()->name, " at ", volume.dims().x,
                           " x ", volume.dims().y, " x ", volume.dims().z,
                           "; loading the full resolution");
    }
    cursor_ = trackball_extent() * 0.5f;
    slice_frames_ = std::make_unique<FrameCache>(loader_.open()->frames->shared_volume());
    for (SliceDisplay& slice : slices_) slice.rendered.reset();

    const JointHistogram& joint = loader_.open()->joint_histogram;
    std::vector<std::uint8_t> pixels;
    pixels.reserve(std::size_t(joint.value_bins()) * joint.gradient_bins() * 4);
    for (int g = joint.gradient_bins() - 1; g >= 0; --g)  // highest gradients on top
        for (int v = 0; v < joint.value_bins(); ++v) {
            auto level = std::uint8_t(std::lround(255.f * joint.log_density(v, g)));
            pixels.insert(pixels.end(), {level, level, level, 255});
        }
    joint_histogram_texture_.upload(joint.value_bins(), joint.gradient_bins(), pixels,
                                    true);
}

void ViewerApp::receive_render() {
    std::optional<RenderResult> result = worker_.take_result();
    if (!result) return;
    if (!result->error.empty()) {
        error_ = result->error;
        return;
    }
    scheduler_.rendered(result->generation, result->level, result->stats.milliseconds);
    const Image& image = result->image;
    image_texture_.upload(image.width(), image.height(),
                          image.to_rgba8(scene_.image.background), true);
    shown_ms_ = result->stats.milliseconds;
    shown_level_ = result->level;
    shown_width_ = image.width();
    shown_height_ = image.height();
    double t = now();
    frame_rate_.shown(t);
    if (result->level == scheduler_.finest()) full_image_ = std::move(result->image);
    if (options_.log_frames)
        std::printf(
            "shown %.1f ms: level %d, %dx%d, %srendered in %.1f ms%s\n", t * 1e3,
            shown_level_, shown_width_, shown_height_,
            result->samples > 0 ? str_cat(result->samples, " samples, ").c_str() : "",
            shown_ms_, scheduler_.refined() ? ", full quality" : "");
}

void ViewerApp::play_input() {
    // The script starts once the volume is shown, so that the regions it names exist.
    if (!loader_.open() || shown_level_ < 0) return;
    std::optional<InputEvent> event = player_.next_frame();
    if (!event) return;
    if (options_.log_frames)
        std::printf("input %.1f ms: event %d %s\n", now() * 1e3, int(event->kind),
                    event->name.c_str());
    switch (event->kind) {
        case InputEvent::Kind::Move: {
            auto region = regions_.find(event->name);
            if (region == regions_.end())
                throw Error(options_.replay,
                            str_cat("no region '", event->name, "' is on screen"));
            const ScreenRect& r = region->second;
            mouse_x_ = r.x0 + event->x * r.width();
            mouse_y_ = r.y0 + event->y * r.height();
            break;
        }
        case InputEvent::Kind::Press:
        case InputEvent::Kind::Release:
            mouse_down_[event->button] = event->kind == InputEvent::Kind::Press;
            break;
        case InputEvent::Kind::Wheel:
            wheel_ += event->amount;
            break;
        case InputEvent::Kind::Panel:
            panel_request_ = event->name;
            break;
        case InputEvent::Kind::Drop:
            open_dropped_file(event->name);
            break;
        case InputEvent::Kind::Key:
            key_pressed_ = *event;
            break;
        case InputEvent::Kind::Save:
            save_scripted_scene(event->name);
            break;
        case InputEvent::Kind::Wait:
            break;
    }
}

void ViewerApp::apply_synthetic_input() {
    // Replaces what the GLFW backend read from the (absent) real mouse.
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(mouse_x_, mouse_y_);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = mouse_down_[b];
    io.MouseWheel += wheel_;
    wheel_ = 0.f;
    // A scripted key is down for one frame, up the next. ImGui's GLFW backend indexes
    // KeysDown by GLFW key codes, which for letters are their upper-case ASCII codes.
    if (key_held_ >= 0) {
        io.KeysDown[key_held_] = false;
        io.KeyCtrl = io.KeyShift = false;
        key_held_ = -1;
    }
    if (key_pressed_) {
        key_held_ = 'A' + (key_pressed_->name[0] - 'a');
        io.KeysDown[key_held_] = true;
        io.KeyCtrl = key_pressed_->ctrl;
        io.KeyShift = key_pressed_->shift;
        key_pressed_.reset();
    }
}

void ViewerApp::record_region(const std::string& name) {
    ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    regions_[name] = {lo.x, lo.y, hi.x, hi.y};
}

void ViewerApp::draw_sidebar() {
    ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(0.f, 0.f));
    ImGui::SetNextWindowSize(ImVec2(kSidebarWidth, io.DisplaySize.y));
    ImGui::Begin("VolVis", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                     ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar |
                     ImGuiWindowFlags_MenuBar);
    draw_edit_menu();
    draw_status_and_files();
    if (ImGui::BeginTabBar("panels")) {
        auto tab = [&](const char* label, const char* name, void (ViewerApp::*draw)()) {
            ImGuiTabItemFlags flags =
                panel_request_ == name ? ImGuiTabItemFlags_SetSelected : 0;
            if (ImGui::BeginTabItem(label, nullptr, flags)) {
                (this->*draw)();
                ImGui::EndTabItem();
            }
        };
        tab("Load", "load", &ViewerApp::draw_load_panel);
        tab("Raycaster", "raycaster", &ViewerApp::draw_raycaster_panel);
        tab("Transfer function", "tf", &ViewerApp::draw_transfer_function_panel);
        tab("2D TF", "tf2d", &ViewerApp::draw_transfer_function_2d_panel);
        tab("Clip", "clip", &ViewerApp::draw_clip_panel);
        panel_request_.clear();
        ImGui::EndTabBar();
    }
    ImGui::End();
}

void ViewerApp::layout_views() {
    ImGuiIO& io = ImGui::GetIO();
    ScreenRect all{kSidebarWidth, 0.f, io.DisplaySize.x, io.DisplaySize.y};
    regions_["window"] = {0.f, 0.f, io.DisplaySize.x, io.DisplaySize.y};
    view_rect_ = all;
    if (four_up_) {
        // As 3D Slicer's four-up layout: axial top left, 3D top right, sagittal bottom
        // left, coronal bottom right.
        float mx = std::round(0.5f * (all.x0 + all.x1)), my = std::round(0.5f * all.y1);
        slices_[0].rect = {all.x0, all.y0, mx - 1.f, my - 1.f};
        view_rect_ = {mx + 1.f, all.y0, all.x1, my - 1.f};
        slices_[1].rect = {all.x0, my + 1.f, mx - 1.f, all.y1};
        slices_[2].rect = {mx + 1.f, my + 1.f, all.x1, all.y1};
    }
    for (const SliceDisplay& slice : slices_)
        if (four_up_)
            regions_[to_string(slice.axis)] = slice.rect;
        else
            regions_.erase(to_string(slice.axis));
    regions_["view"] = view_rect_;
}

void ViewerApp::handle_shortcuts() {
    ImGuiIO& io = ImGui::GetIO();
    // Text fields have their own undo.
    if (!io.KeyCtrl || io.WantTextInput) return;
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z), false))
        io.KeyShift ? redo() : undo();
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Y), false)) redo();
}

void ViewerApp::handle_view_input() {
    ImGuiIO& io = ImGui::GetIO();
    if (!trackball_) return;
    // The shorter side of the image shown spans [-1, 1], as the camera's view does.
    float half = 0.5f * std::min(image_rect_.width(), image_rect_.height());
    if (half <= 0.f) return;
    float cx = 0.5f * (image_rect_.x0 + image_rect_.x1);
    float cy = 0.5f * (image_rect_.y0 + image_rect_.y1);
    auto point = [&](float x, float y) {
        return ViewPoint{(x - cx) / half, (cy - y) / half};
    };

    bool over_view =
        !io.WantCaptureMouse && view_rect_.contains(io.MousePos.x, io.MousePos.y);
    // A press on a crop box handle moves that face; elsewhere it turns the volume.
    std::optional<CropFace> face;
    if (over_view && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && show_crop_handles_ &&
        scene_.clip.crop && !image_texture_.empty())
        face = pick_crop_handle(view_camera(), *scene_.clip.crop,
                                to_image(io.MousePos.x, io.MousePos.y),
                                8.f * float(scene_.image.width) / image_rect_.width());
    if (face) drag_ = Drag::CropFace, crop_face_ = *face;
    if (over_view && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !face)
        drag_ = Drag::Rotate;
    if (over_view && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) drag_ = Drag::Pan;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) ||
        ImGui::IsMouseClicked(ImGuiMouseButton_Right))
        drag_x_ = io.MousePos.x, drag_y_ = io.MousePos.y;
    if ((drag_ != Drag::Pan && !io.MouseDown[0]) ||
        (drag_ == Drag::Pan && !io.MouseDown[1]))
        drag_ = Drag::None;
    bool moved = io.MousePos.x != drag_x_ || io.MousePos.y != drag_y_;
    if ((drag_ == Drag::Rotate || drag_ == Drag::Pan) && moved) {
        ViewPoint from = point(drag_x_, drag_y_),
                  to = point(io.MousePos.x, io.MousePos.y);
        if (drag_ == Drag::Rotate)
            trackball_->rotate(from, to);
        else
            trackball_->pan(from, to);
    }
    if (drag_ == Drag::CropFace && moved && scene_.clip.crop)
        scene_.clip.crop = drag_crop_face(
            view_camera(), *scene_.clip.crop, crop_face_, to_image(drag_x_, drag_y_),
            to_image(io.MousePos.x, io.MousePos.y), trackball_extent());
    if (drag_ != Drag::None) drag_x_ = io.MousePos.x, drag_y_ = io.MousePos.y;
    if (over_view && io.MouseWheel != 0.f) trackball_->zoom(io.MouseWheel);
    // Reset view, the projection and the field of view also move the trackball.
    if (ViewSettings view = trackball_->view(); view != trackball_view_)
        scene_.view = trackball_view_ = view;
}

void ViewerApp::handle_slice_input() {
    if (!four_up_ || !loader_.open()) return;
    ImGuiIO& io = ImGui::GetIO();
    Vec3f extent = trackball_extent();
    for (int i = 0; i < 3; ++i) {
        SliceDisplay& slice = slices_[i];
        if (!slice.view || io.WantCaptureMouse ||
            !slice.rect.contains(io.MousePos.x, io.MousePos.y))
            continue;
        if (ImGui::IsMouseClicked(ImGuiMouseButton_Left))
            drag_ = Drag::Cursor, cursor_slice_ = i;
        // The wheel steps the slice by a voxel.
        int axis = int(slice.axis);
        float spacing = loader_.open()->frames->volume().spacing()[axis];
        cursor_[axis] =
            std::clamp(cursor_[axis] + io.MouseWheel * spacing, 0.f, extent[axis]);
    }
    if (drag_ != Drag::Cursor) return;
    const SliceDisplay& slice = slices_[cursor_slice_];
    ImVec2 scale = io.DisplayFramebufferScale;
    Vec3f p = slice.view->world_point({(io.MousePos.x - slice.rect.x0) * scale.x - 0.5f,
                                       (io.MousePos.y - slice.rect.y0) * scale.y - 0.5f});
    for (int a = 0; a < 3; ++a) cursor_[a] = std::clamp(p[a], 0.f, extent[a]);
}

void ViewerApp::draw_slices() {
    if (!four_up_ || !slice_frames_) return;
    ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    for (SliceDisplay& slice : slices_) {
        const ScreenRect& r = slice.rect;
        int width = int(std::lround(r.width() * scale.x)),
            height = int(std::lround(r.height() * scale.y));
        if (width <= 0 || height <= 0) continue;
        slice.view.emplace(scene_, trackball_extent(), slice.axis, slice.orientation,
                           cursor_, width, height);
        if (slice.rendered != slice.view->scene()) {
            const LoadedVolume& loaded = *loader_.open();
            Image image = slice_frames_->render(
                scene_for_level(slice.view->scene(), loaded.world_extent,
                                loaded.world_spacing, slice_frames_->volume()));
            slice.texture.upload(image.width(), image.height(),
                                 image.to_rgba8(scene_.image.background), true);
            slice.rendered = slice.view->scene();
        }
        draw->AddImage(slice.texture.imgui_id(), ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1));
        // The cross-hairs: the other two slices through the cursor.
        ImagePoint c = slice.view->image_position(cursor_);
        float cx = r.x0 + (c.x + 0.5f) / scale.x, cy = r.y0 + (c.y + 0.5f) / scale.y;
        ImU32 color = IM_COL32(255, 220, 60, 200);
        draw->AddLine(ImVec2(r.x0, cy), ImVec2(r.x1, cy), color);
        draw->AddLine(ImVec2(cx, r.y0), ImVec2(cx, r.y1), color);
        int axis = int(slice.axis);
        std::string label = str_cat(to_string(slice.axis), "  ", "xyz"[axis], " = ",
                                    std::lround(cursor_[axis] * 10.f) / 10.0);
        draw->AddText(ImVec2(r.x0 + 6.f, r.y0 + 4.f), IM_COL32(255, 255, 255, 255),
                      label.c_str());
    }
}

bool ViewerApp::gesture_in_progress() const {
    return drag_ != Drag::None || ImGui::IsAnyItemActive();
}

Scene ViewerApp::scene_for_history() const {
    // The size the view gives the image is no step of its own.
    Scene scene = scene_;
    if (image_follows_view_) scene.image.width = scene.image.height = 0;
    return scene;
}

void ViewerApp::record_history() {
    history_.record(scene_for_history(), gesture_in_progress());
}

void ViewerApp::restore_scene(const Scene& scene) {
    ImageSettings image = scene_.image;
    scene_ = scene;
    if (image_follows_view_)
        scene_.image.width = image.width, scene_.image.height = image.height;
    reset_trackball(scene_.view);
    tf_editor_.select(std::nullopt);
    int widgets = int(scene_.transfer_function_2d.widgets().size());
    if (std::optional<int> w = tf2d_editor_->selected(); w && *w >= widgets)
        tf2d_editor_->select(widgets > 0 ? std::optional<int>(0) : std::nullopt);
}

void ViewerApp::undo() {
    if (std::optional<Scene> scene = history_.undo()) restore_scene(*scene);
}

void ViewerApp::redo() {
    if (std::optional<Scene> scene = history_.redo()) restore_scene(*scene);
}

void ViewerApp::fit_image_to_view() {
    if (!image_follows_view_ || !loader_.open()) return;
    // HiDPI: the framebuffer has more pixels than the window has units.
    ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    int width = int(std::lround(view_rect_.width() * scale.x));
    int height = int(std::lround(view_rect_.height() * scale.y));
    if (width <= 0 || height <= 0) return;  // minimised
    scene_.image.width = width;
    scene_.image.height = height;
}

void ViewerApp::schedule_render() {
    if (!loader_.open()) return;
    double t = now();
    if (scene_ != scheduled_scene_) {
        // Input in progress keeps the quality coarse: a view drag, a widget held, a wheel.
        bool interactive = drag_ != Drag::None || ImGui::IsAnyItemActive() ||
                           ImGui::GetIO().MouseWheel != 0.f;
        scheduler_.changed(t, interactive, full_quality_frames(scene_));
        scheduled_scene_ = scene_;
    }
    std::optional<int> level = scheduler_.next(t);
    // Path tracing submits the finest level again for each frame of samples.
    if (!level ||
        (scheduler_.generation() == submitted_generation_ && *level == submitted_level_ &&
         scheduler_.full_frames() == submitted_full_frames_))
        return;
    submitted_generation_ = scheduler_.generation();
    submitted_level_ = *level;
    submitted_full_frames_ = scheduler_.full_frames();
    const QualityLevel& quality = scheduler_.level(*level);
    LevelJob job = level_job(*loader_.open(), scene_at_quality(scene_, quality),
                             quality.volume_level);
    worker_.submit({job.frames, job.scene, submitted_generation_, *level});
}

void ViewerApp::draw_view() {
    image_rect_ = {};
    if (image_texture_.empty()) return;
    // Fit the scene's image size (not the coarse frame's) into the view, centred, so
    // that coarse and fine frames cover the same area.
    float scale = std::min(view_rect_.width() / float(scene_.image.width),
                           view_rect_.height() / float(scene_.image.height));
    float w = scale * float(scene_.image.width), h = scale * float(scene_.image.height);
    float x0 = view_rect_.x0 + 0.5f * (view_rect_.width() - w);
    float y0 = view_rect_.y0 + 0.5f * (view_rect_.height() - h);
    image_rect_ = {x0, y0, x0 + w, y0 + h};
    ImGui::GetBackgroundDrawList()->AddImage(image_texture_.imgui_id(), ImVec2(x0, y0),
                                             ImVec2(x0 + w, y0 + h));
}

bool ViewerApp::script_done() const {
    return frame_ >= options_.frames && player_.finished() && loader_.open() &&
           !loader_.loading() && scheduler_.refined() && !worker_.busy();
}

void ViewerApp::save_scene_file() {
    if (!overwrite_guard_.allow(scene_path_)) {
        message_ = overwrite_guard_.warning();
        return;
    }
    try {
        write_scene_file(scene_, scene_path_);
        message_ = str_cat("Saved ", scene_path_);
    } catch (const Error& e) {
        error_ = e.what();
    }
}

void ViewerApp::check_spares_files_read(const std::string& path) const {
    std::vector<std::string> read = options_.inputs();
    read.insert(read.end(), dropped_.begin(), dropped_.end());
    check_outputs_spare_inputs({path}, read);
}

void ViewerApp::save_scripted_scene(const std::string& path) {
    check_spares_files_read(path);
    write_scene_file(scene_, path);
}

void ViewerApp::save_screenshot(const std::string& path) {
    try {
        io::write_png(path, window_.read_pixels());
        message_ = str_cat("Saved ", path);
    } catch (const Error& e) {
        error_ = e.what();
        if (options_.scripted()) throw;
    }
}

void ViewerApp::finish_script() {
    if (!options_.save_scene.empty()) {
        check_spares_files_read(options_.save_scene);
        write_scene_file(scene_, options_.save_scene);
    }
    if (!options_.save_render.empty()) {
        check_spares_files_read(options_.save_render);
        io::write_png(options_.save_render,
                      {full_image_.width(), full_image_.height(),
                       full_image_.to_rgba8(scene_.image.background)});
    }
}

void ViewerApp::run() {
    bool finishing = false;
    while (!window_.should_close()) {
        double frame_start = now();
        bool idle = !loader_.loading() && !worker_.busy() &&
                    !scheduler_.next(frame_start) && !scheduler_.interacting(frame_start);
        window_.process_events(options_.scripted() ? 0.0 : (idle ? 0.5 : kFramePeriod));
        for (const std::string& file : window_.take_dropped_files())
            open_dropped_file(file);
        receive_volume();
        receive_render();
        if (options_.scripted()) play_input();

        window_.begin_frame();
        if (options_.scripted()) apply_synthetic_input();
        ImGui::NewFrame();
        draw_sidebar();
        layout_views();
        handle_shortcuts();
        handle_view_input();
        handle_slice_input();
        fit_image_to_view();
        if (loader_.open()) record_history();
        schedule_render();
        draw_view();
        draw_slices();
        draw_view_overlays();
        ImGui::EndFrame();
        // A finished script draws one last frame, with the final image and status.
        window_.render_frame();
        if (screenshot_requested_) {
            if (overwrite_guard_.allow(screenshot_path_))
                save_screenshot(screenshot_path_);
            else
                message_ = overwrite_guard_.warning();
            screenshot_requested_ = false;
        }
        if (finishing) {
            if (!options_.screenshot.empty()) {
                check_spares_files_read(options_.screenshot);
                save_screenshot(options_.screenshot);
            }
            finish_script();
            return;
        }
        window_.present();
        ++frame_;
        if (options_.log_frames && message_ != logged_message_)
            std::printf("message: %s\n", message_.c_str());
        if (options_.log_frames && error_ != logged_error_)
            std::printf(error_.empty() ? "error dismissed\n" : "error: %s\n",
                        error_.c_str());
        if (options_.log_frames && four_up_ && cursor_ != logged_cursor_)
            std::printf("cursor %.3f %.3f %.3f\n", cursor_.x, cursor_.y, cursor_.z);
        logged_message_ = message_;
        logged_error_ = error_;
        logged_cursor_ = cursor_;

        if (options_.scripted()) {
            finishing = script_done();
            if (frame_start > kScriptTimeout)
                throw Error("view", "the scripted run did not finish in time");
            double rest = kFramePeriod - (now() - frame_start);
            if (rest > 0.0)
                std::this_thread::sleep_for(std::chrono::duration<double>(rest));
        }
    }
}

}  // namespace volvis::viewer
