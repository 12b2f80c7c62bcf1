// ViewerApp: the interactive viewer. It owns the Scene the panels edit and shows the Image
// the renderer makes of it; everything about sampling, shading and compositing stays in
// render(). The rules of interaction live in src/volvis/viewer/ (trackball, editors,
// scheduler), which this class only wires to the mouse and the window.
#pragma once

#include <imgui.h>

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gl_texture.h"
#include "gui_window.h"
#include "viewer_options.h"
#include "volvis/render/camera.h"
#include "volvis/render/image.h"
#include "volvis/scene/scene.h"
#include "volvis/viewer/control_point_editor.h"
#include "volvis/viewer/crop_box_handles.h"
#include "volvis/viewer/frame_rate_counter.h"
#include "volvis/viewer/input_script.h"
#include "volvis/viewer/overwrite_guard.h"
#include "volvis/viewer/refinement_scheduler.h"
#include "volvis/viewer/render_worker.h"
#include "volvis/viewer/scene_history.h"
#include "volvis/viewer/slice_view.h"
#include "volvis/viewer/trackball.h"
#include "volvis/viewer/triangle_widget_editor.h"
#include "volvis/viewer/volume_loader.h"

namespace volvis::viewer {

// A rectangle of the window in pixels, as ImGui measures it.
struct ScreenRect {
    float x0 = 0.f, y0 = 0.f, x1 = 0.f, y1 = 0.f;
    float width() const { return x1 - x0; }
    float height() const { return y1 - y0; }
    bool contains(float x, float y) const {
        return x >= x0 && x < x1 && y >= y0 && y < y1;
    }
};

class ViewerApp {
  public:
    explicit ViewerApp(const ViewerOptions& options);
    void run();

  private:
    using Clock = std::chrono::steady_clock;
    // What a drag that began in the view moves: the camera, a crop box face, or the
    // cursor in a slice.
    enum class Drag { None, Rotate, Pan, CropFace, Cursor };

    // The frame loop, in order.
    double now() const;
    void receive_volume();
    void receive_render();
    void play_input();
    void apply_synthetic_input();
    void draw_sidebar();
    void layout_views();
    void handle_shortcuts();
    void handle_view_input();
    void handle_slice_input();
    void fit_image_to_view();
    void schedule_render();
    void draw_view();
    void draw_slices();
    void record_history();
    bool script_done() const;
    void finish_script();

    // Panels (viewer_panels.cpp, transfer_function_panels.cpp).
    void draw_status_and_files();
    void draw_error_banner();
    void draw_load_panel();
    void draw_file_browser();
    void draw_raycaster_panel();
    void draw_transfer_function_panel();
    void draw_transfer_function_2d_panel();
    void draw_clip_panel();
    void draw_edit_menu();
    // Overlays on the 3D view (view_overlays.cpp): the crop box and its handles, the
    // slices' outlines and the cursor, the orientation axes, the colour legend.
    void draw_view_overlays();
    void draw_crop_box(ImDrawList* draw, const Camera& camera);
    void draw_slice_outlines(ImDrawList* draw, const Camera& camera);
    void draw_orientation_axes(ImDrawList* draw, const Camera& camera);
    void draw_color_legend(ImDrawList* draw);

    // Undo and redo of scene changes.
    void undo();
    void redo();
    void restore_scene(const Scene& scene);
    Scene scene_for_history() const;
    bool gesture_in_progress() const;

    void install_scene(const Scene& scene);
    void reset_trackball(const ViewSettings& view);
    void load_scene_file(const std::string& path);
    void open_dropped_file(const std::string& path);
    void save_scene_file();
    // Throws Error where `path` is a file the run read: one it started from
    // (ViewerOptions::inputs()) or one dropped on the window. What a run writes is
    // checked against what it started from before the window opens, and against all of
    // them here, as it writes.
    void check_spares_files_read(const std::string& path) const;
    // A script's save event: the scene to `path` (check_spares_files_read()).
    void save_scripted_scene(const std::string& path);
    void save_screenshot(const std::string& path);
    void record_region(const std::string& name);
    ValueRange value_range() const;
    Vec3f trackball_extent() const;  // the volume box in world units
    // The camera of the 3D view's image, and the maps between its pixels and the screen.
    Camera view_camera() const;
    ImagePoint to_image(float screen_x, float screen_y) const;
    ImVec2 to_screen(ImagePoint pixel) const;

    ViewerOptions options_;
    std::optional<Scene> start_scene_;  // --scene, read before the window opens
    GuiWindow window_;
    GlTexture image_texture_, joint_histogram_texture_;
    Clock::time_point start_ = Clock::now();

    // The volume and the scene being edited (always resolved against the volume).
    VolumeLoader loader_;
    Scene scene_, scheduled_scene_;
    bool first_volume_ = true;
    std::optional<Trackball> trackball_;
    // The trackball's view when it was last set or moved: the scene takes the trackball's
    // view only when that changes, so a scene's own camera is kept exactly (no drift
    // through the trackball's arithmetic) until the user moves it.
    ViewSettings trackball_view_;
    ControlPointEditor tf_editor_;
    std::optional<TriangleWidgetEditor> tf2d_editor_;
    // The image is rendered at the view's size in framebuffer pixels, following the window,
    // unless a scene or the resolution field gave it a size of its own.
    bool image_follows_view_ = true;
    Drag drag_ = Drag::None;
    float drag_x_ = 0.f, drag_y_ = 0.f;
    CropFace crop_face_;    // the face a Drag::CropFace moves
    int cursor_slice_ = 0;  // the slice a Drag::Cursor moves the cursor in
    bool show_crop_handles_ = true;
    SceneHistory history_;

    // The four-up layout: the slices through the cursor (world units) beside the 3D view,
    // rendered on this thread from a FrameCache of their own (the worker owns the other).
    struct SliceDisplay {
        explicit SliceDisplay(SliceAxis a)
            : axis(a), orientation(default_slice_orientation(a)) {}
        SliceAxis axis;
        SliceOrientation orientation;  // turned as the scene's camera when it was opened
        ScreenRect rect;
        std::optional<SliceView> view;
        std::optional<Scene> rendered;  // the scene its texture shows
        GlTexture texture;
    };
    bool four_up_ = false;
    Vec3f cursor_{0.f, 0.f, 0.f};
    std::unique_ptr<FrameCache> slice_frames_;
    std::array<SliceDisplay, 3> slices_{SliceDisplay(SliceAxis::Axial),
                                        SliceDisplay(SliceAxis::Sagittal),
                                        SliceDisplay(SliceAxis::Coronal)};
    Vec3f logged_cursor_{0.f, 0.f, 0.f};

    // Rendering.
    RefinementScheduler scheduler_;
    RenderWorker worker_;
    std::uint64_t submitted_generation_ = 0;
    int submitted_level_ = -1;
    int submitted_full_frames_ = 0;  // RefinementScheduler::full_frames() when submitted
    Image full_image_;               // the latest full-quality frame, for --save-render
    double shown_ms_ = 0.0;
    int shown_level_ = -1, shown_width_ = 0, shown_height_ = 0;
    FrameRateCounter frame_rate_;

    // Panels' own state.
    std::string panel_request_;
    bool log_histogram_ = true;
    std::string browser_folder_, open_path_, scene_path_ = "scene.json",
                                             screenshot_path_ = "screenshot.png";
    io::ReadOptions open_options_;
    bool open_headerless_ = false;
    // The latest message, replaced by the next; the latest error, shown apart in a banner
    // until dismissed.
    std::string message_, logged_message_, error_, logged_error_;
    OverwriteGuard overwrite_guard_;  // for the Save buttons
    bool screenshot_requested_ = false;

    // Scripted runs: the input script, the mouse it moves, the regions it names.
    InputPlayer player_;
    float mouse_x_ = -1.f, mouse_y_ = -1.f, wheel_ = 0.f;
    bool mouse_down_[3] = {false, false, false};
    std::optional<InputEvent> key_pressed_;  // to press in the next frame
    std::vector<std::string> dropped_;       // the files dropped on the window
    int key_held_ = -1;                      // the key code pressed in this frame
    std::map<std::string, ScreenRect> regions_;
    ScreenRect view_rect_, image_rect_;
    int frame_ = 0;
};

}  // namespace volvis::viewer
