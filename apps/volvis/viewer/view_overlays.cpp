// What the 3D view draws over the image: the crop box with its face handles, the slices'
// outlines and the cursor of the four-up layout, the orientation axes and the colour
// legend of the active transfer function. Positions come from the camera the image was
// rendered with (Camera::image_position), so the overlays sit on the volume.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "viewer_app.h"
#include "volvis/viewer/axis_labels.h"
#include "volvis/viewer/axis_ticks.h"

namespace volvis::viewer {

namespace {

// The slices' colours, as 3D Slicer's red (axial), yellow (sagittal) and green (coronal)
// views; indexed by SliceAxis.
constexpr ImU32 kSliceColors[3] = {
    IM_COL32(230, 200, 40, 255), IM_COL32(90, 200, 90, 255), IM_COL32(230, 80, 70, 255)};
constexpr ImU32 kAxisColors[3] = {IM_COL32(240, 80, 70, 255), IM_COL32(90, 220, 90, 255),
                                  IM_COL32(90, 140, 255, 255)};

// The corner of a box: bit a of `corner` picks max over min along axis a.
Vec3f box_corner(Vec3f lo, Vec3f hi, int corner) {
    return {corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z};
}

}  // namespace

void ViewerApp::draw_view_overlays() {
    if (image_texture_.empty() || !loader_.open() || image_rect_.width() <= 0.f) return;
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    draw->PushClipRect(ImVec2(view_rect_.x0, view_rect_.y0),
                       ImVec2(view_rect_.x1, view_rect_.y1), true);
    Camera camera = view_camera();
    if (scene_.clip.crop && show_crop_handles_) draw_crop_box(draw, camera);
    if (four_up_) draw_slice_outlines(draw, camera);
    draw_orientation_axes(draw, camera);
    draw_color_legend(draw);
    draw->PopClipRect();
}

void ViewerApp::draw_crop_box(ImDrawList* draw, const Camera& camera) {
    const CropBox& box = *scene_.clip.crop;
    ImU32 edge_color = IM_COL32(120, 200, 255, 200);
    // The 12 edges join corners that differ in one bit.
    for (int a = 0; a < 8; ++a)
        for (int bit : {1, 2, 4}) {
            int b = a | bit;
            if (b == a) continue;
            auto p = camera.image_position(box_corner(box.min, box.max, a));
            auto q = camera.image_position(box_corner(box.min, box.max, b));
            if (p && q) draw->AddLine(to_screen(*p), to_screen(*q), edge_color, 1.5f);
        }
    std::array<std::optional<ImagePoint>, 6> handles = crop_handle_positions(camera, box);
    std::array<CropFace, 6> faces = crop_faces();
    for (int i = 0; i < 6; ++i) {
        if (!handles[i]) continue;
        bool held = drag_ == Drag::CropFace && crop_face_ == faces[i];
        ImVec2 at = to_screen(*handles[i]);
        draw->AddCircleFilled(at, held ? 7.f : 5.5f, kAxisColors[faces[i].axis]);
        draw->AddCircle(at, held ? 7.f : 5.5f, IM_COL32(255, 255, 255, 255), 0, 1.5f);
    }
}

void ViewerApp::draw_slice_outlines(ImDrawList* draw, const Camera& camera) {
    Vec3f extent = trackball_extent();
    for (const SliceDisplay& slice : slices_) {
        // The slice's rectangle: the box's corners with the slice's coordinate.
        int axis = int(slice.axis);
        Vec3f lo{0.f, 0.f, 0.f}, hi = extent;
        lo[axis] = hi[axis] = cursor_[axis];
        int u = (axis + 1) % 3, v = (axis + 2) % 3;
        int order[4] = {0, 1 << u, (1 << u) | (1 << v), 1 << v};
        ImVec2 points[4];
        bool visible = true;
        for (int i = 0; i < 4; ++i) {
            auto p = camera.image_position(box_corner(lo, hi, order[i]));
            visible &= p.has_value();
            if (p) points[i] = to_screen(*p);
        }
        if (visible)
            draw->AddPolyline(points, 4, kSliceColors[axis], ImDrawFlags_Closed, 1.5f);
    }
    if (auto c = camera.image_position(cursor_)) {
        ImVec2 at = to_screen(*c);
        draw->AddCircle(at, 4.f, IM_COL32(255, 220, 60, 255), 0, 2.f);
    }
}

void ViewerApp::draw_orientation_axes(ImDrawList* draw, const Camera& camera) {
    // In the lower left corner: each world axis as the camera turns it, +z towards the
    // viewer drawn last so that it lies on top, labelled with its anatomical letter where
    // the volume has patient orientation.
    const std::array<std::string, 3> labels =
        orientation_axis_labels(loader_.open()->frames->volume().orientation());
    ImVec2 origin(view_rect_.x0 + 45.f, view_rect_.y1 - 45.f);
    float length = 32.f;
    int order[3] = {0, 1, 2};
    auto depth = [&](int a) { return -camera.forward()[a]; };  // towards the viewer
    std::sort(order, order + 3, [&](int a, int b) { return depth(a) < depth(b); });
    draw->AddCircleFilled(origin, 3.f, IM_COL32(220, 220, 220, 255));
    for (int a : order) {
        ImVec2 tip(origin.x + length * camera.right()[a],
                   origin.y - length * camera.up()[a]);
        draw->AddLine(origin, tip, kAxisColors[a], 2.5f);
        draw->AddText(ImVec2(tip.x - 3.f + 6.f * camera.right()[a],
                             tip.y - 7.f - 6.f * camera.up()[a]),
                      kAxisColors[a], labels[std::size_t(a)].c_str());
    }
}

void ViewerApp::draw_color_legend(ImDrawList* draw) {
    // The colours the image's values take: the 1D transfer function in compositing (and
    // in the slicer and MIP when they use it), the grey ramp of the slicer and MIP
    // otherwise. The isosurface and the 2D function have no colour per value.
    bool uses_tf =
        scene_.mode == RenderMode::Composite ||
        (scene_.mode == RenderMode::Slicer && scene_.slicer.use_transfer_function) ||
        (scene_.mode == RenderMode::Mip && scene_.mip.use_transfer_function);
    bool grey =
        (scene_.mode == RenderMode::Slicer || scene_.mode == RenderMode::Mip) && !uses_tf;
    if (!uses_tf && !grey) return;
    ValueRange range = value_range();
    if (!(range.max > range.min)) return;
    float height = std::min(260.f, 0.5f * view_rect_.height()), width = 16.f;
    ImVec2 hi(view_rect_.x1 - 12.f,
              view_rect_.y0 + 0.5f * (view_rect_.height() + height));
    ImVec2 lo(hi.x - width, hi.y - height);
    regions_["legend"] = {lo.x, lo.y, hi.x, hi.y};
    // Colour on the left half, opacity as a white bar on the right (for the function).
    int rows = int(height);
    for (int i = 0; i < rows; ++i) {
        float value =
            range.max - (float(i) + 0.5f) / float(rows) * (range.max - range.min);
        float y0 = lo.y + float(i), y1 = y0 + 1.f;
        if (grey) {
            float g = (value - range.min) / (range.max - range.min);
            draw->AddRectFilled(ImVec2(lo.x, y0), ImVec2(hi.x, y1),
                                ImGui::ColorConvertFloat4ToU32(ImVec4(g, g, g, 1.f)));
            continue;
        }
        Rgba c = scene_.transfer_function.evaluate(value);
        draw->AddRectFilled(ImVec2(lo.x, y0), ImVec2(lo.x + 0.6f * width, y1),
                            ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, 1.f)));
        float a = std::clamp(c.a, 0.f, 1.f);
        draw->AddRectFilled(ImVec2(lo.x + 0.6f * width, y0), ImVec2(hi.x, y1),
                            ImGui::ColorConvertFloat4ToU32(ImVec4(a, a, a, 1.f)));
    }
    draw->AddRect(ImVec2(lo.x - 1.f, lo.y - 1.f), ImVec2(hi.x + 1.f, hi.y + 1.f),
                  IM_COL32(200, 200, 200, 255));
    AxisTicks ticks = nice_ticks(range.min, range.max, 6);
    for (float value : ticks.values) {
        float y = hi.y - (value - range.min) / (range.max - range.min) * height;
        draw->AddLine(ImVec2(lo.x - 5.f, y), ImVec2(lo.x - 1.f, y),
                      IM_COL32(220, 220, 220, 255));
        std::string label = tick_label(value, ticks.step);
        ImVec2 size = ImGui::CalcTextSize(label.c_str());
        draw->AddText(ImVec2(lo.x - 8.f - size.x, y - 0.5f * size.y),
                      IM_COL32(230, 230, 230, 255), label.c_str());
    }
    const char* title = grey ? "value" : "colour | opacity";
    ImVec2 size = ImGui::CalcTextSize(title);
    draw->AddText(ImVec2(hi.x - size.x, lo.y - size.y - 4.f),
                  IM_COL32(230, 230, 230, 255), title);
}

}  // namespace volvis::viewer
