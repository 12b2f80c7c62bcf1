// The 1D and 2D transfer-function editors: plots drawn with ImGui, whose mouse input goes
// to ControlPointEditor and TriangleWidgetEditor.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "parameter_controls.h"
#include "viewer_app.h"
#include "volvis/viewer/active_preset.h"
#include "volvis/viewer/axis_ticks.h"

namespace volvis::viewer {

namespace {

constexpr float kHandleRadius = 5.f;  // pixels
constexpr float kAxisMargin = 44.f;   // pixels left of a plot for its y labels

ImU32 color_u32(Rgb c, float alpha = 1.f) {
    return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha));
}

// Maps data values and a second quantity (opacity, gradient) to plot pixels and back.
struct PlotFrame {
    ImVec2 lo, hi;  // the plot's rectangle
    ValueRange x, y;
    float to_x(float value) const {
        return lo.x + (value - x.min) / (x.max - x.min) * (hi.x - lo.x);
    }
    float to_y(float v) const {
        return hi.y - (v - y.min) / (y.max - y.min) * (hi.y - lo.y);
    }
    float from_x(float px) const {
        return x.min + (px - lo.x) / (hi.x - lo.x) * (x.max - x.min);
    }
    float from_y(float py) const {
        return y.min + (hi.y - py) / (hi.y - lo.y) * (y.max - y.min);
    }
    // The data size of `pixels` pixels along each axis.
    float dx(float pixels) const { return pixels * (x.max - x.min) / (hi.x - lo.x); }
    float dy(float pixels) const { return pixels * (y.max - y.min) / (hi.y - lo.y); }
};

// An invisible button of `height` over the panel's width, less the margin of the y
// labels, that takes both mouse buttons.
PlotFrame plot_area(const char* id, float height, ValueRange x, ValueRange y) {
    ImGui::SetCursorPosX(ImGui::GetCursorPosX() + kAxisMargin);
    ImVec2 size(ImGui::GetContentRegionAvail().x, height);
    ImGui::InvisibleButton(
        id, size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    PlotFrame frame{ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), x, y};
    if (frame.x.max <= frame.x.min) frame.x.max = frame.x.min + 1.f;
    if (frame.y.max <= frame.y.min) frame.y.max = frame.y.min + 1.f;
    ImGui::GetWindowDrawList()->AddRectFilled(frame.lo, frame.hi,
                                              IM_COL32(25, 25, 30, 255));
    return frame;
}

// Ticks with value labels below the plot and along its left side, and a title for each
// axis; reserves the row of x labels under the plot.
void draw_axes(const PlotFrame& plot, const char* x_title, const char* y_title) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    ImU32 tick_color = IM_COL32(200, 200, 200, 255),
          grid_color = IM_COL32(255, 255, 255, 28);
    float text_height = ImGui::GetTextLineHeight();
    AxisTicks x_ticks = nice_ticks(plot.x.min, plot.x.max, 6);
    for (float value : x_ticks.values) {
        float x = plot.to_x(value);
        draw->AddLine(ImVec2(x, plot.lo.y), ImVec2(x, plot.hi.y), grid_color);
        draw->AddLine(ImVec2(x, plot.hi.y), ImVec2(x, plot.hi.y + 4.f), tick_color);
        std::string label = tick_label(value, x_ticks.step);
        float w = ImGui::CalcTextSize(label.c_str()).x;
        float left = std::clamp(x - 0.5f * w, plot.lo.x - 4.f, plot.hi.x - w);
        draw->AddText(ImVec2(left, plot.hi.y + 5.f), tick_color, label.c_str());
    }
    AxisTicks y_ticks = nice_ticks(plot.y.min, plot.y.max, 5);
    for (float value : y_ticks.values) {
        float y = plot.to_y(value);
        draw->AddLine(ImVec2(plot.lo.x, y), ImVec2(plot.hi.x, y), grid_color);
        draw->AddLine(ImVec2(plot.lo.x - 4.f, y), ImVec2(plot.lo.x, y), tick_color);
        std::string label = tick_label(value, y_ticks.step);
        float w = ImGui::CalcTextSize(label.c_str()).x;
        float top =
            std::clamp(y - 0.5f * text_height, plot.lo.y, plot.hi.y - text_height);
        draw->AddText(ImVec2(plot.lo.x - 6.f - w, top), tick_color, label.c_str());
    }
    // The y title over the labels, the x title left of the x labels, under the y ones.
    draw->AddText(ImVec2(plot.lo.x - kAxisMargin, plot.lo.y - text_height - 2.f),
                  tick_color, y_title);
    draw->AddText(ImVec2(plot.lo.x - kAxisMargin, plot.hi.y + 5.f),
                  ImGui::GetColorU32(ImGuiCol_TextDisabled), x_title);
    ImGui::Dummy(ImVec2(plot.hi.x - plot.lo.x, text_height + 6.f));
}

}  // namespace

void ViewerApp::draw_transfer_function_panel() {
    if (!loader_.open()) return;
    TransferFunction1D& tf = scene_.transfer_function;
    ValueRange range = value_range();
    range.min = std::min(range.min, tf.points().front().value);
    range.max = std::max(range.max, tf.points().back().value);

    ImGui::Checkbox("log histogram", &log_histogram_);
    ImGui::Dummy(ImVec2(0.f, ImGui::GetTextLineHeight()));  // the y axis title
    PlotFrame plot = plot_area("tf_plot", 200.f, range, {0.f, 1.f});
    record_region("tf");
    bool hovered = ImGui::IsItemHovered();
    ImDrawList* draw = ImGui::GetWindowDrawList();

    // The histogram of the volume, under the curve.
    const Histogram1D& histogram = loader_.open()->histogram;
    double top = double(std::max<std::uint64_t>(histogram.max_count(), 1));
    for (int bin = 0; bin < histogram.bin_count(); ++bin) {
        double c = double(histogram.count(bin));
        float h = float(log_histogram_ ? std::log1p(c) / std::log1p(top) : c / top);
        draw->AddRectFilled(ImVec2(plot.to_x(histogram.lower(bin)), plot.to_y(h)),
                            ImVec2(plot.to_x(histogram.lower(bin + 1)), plot.hi.y),
                            IM_COL32(90, 90, 100, 255));
    }
    // The opacity curve and its control points.
    const std::vector<ControlPoint>& points = tf.points();
    std::vector<ImVec2> curve;
    for (const ControlPoint& p : points)
        curve.emplace_back(plot.to_x(p.value), plot.to_y(p.color.a));
    draw->AddPolyline(curve.data(), int(curve.size()), IM_COL32(240, 240, 240, 255), 0,
                      2.f);
    for (int i = 0; i < int(points.size()); ++i) {
        bool selected = tf_editor_.selected() == i;
        draw->AddCircleFilled(curve[i], kHandleRadius, color_u32(points[i].color.rgb()));
        draw->AddCircle(
            curve[i], kHandleRadius + 1.f,
            selected ? IM_COL32(255, 200, 0, 255) : IM_COL32(255, 255, 255, 255), 0,
            selected ? 2.5f : 1.f);
    }

    // Mouse: left grabs or adds, drag moves, right deletes.
    ImVec2 mouse = ImGui::GetIO().MousePos;
    TfPosition at{plot.from_x(mouse.x), plot.from_y(mouse.y)};
    TfTolerance tolerance{plot.dx(kHandleRadius + 2.f), plot.dy(kHandleRadius + 2.f)};
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) tf_editor_.press(tf, at, tolerance);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right))
        tf_editor_.remove(tf, at, tolerance);
    if (tf_editor_.dragging()) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left))
            tf_editor_.drag(tf, at);
        else
            tf_editor_.release();
    }

    draw_axes(plot, "value", "opacity");
    // The colour strip: the function's colour over the same value axis.
    ImGui::SetCursorPosX(ImGui::GetCursorPosX() + kAxisMargin);
    ImVec2 strip_lo = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(plot.hi.x - plot.lo.x, 16.f));
    int steps = int(plot.hi.x - plot.lo.x);
    for (int i = 0; i < steps; ++i) {
        Rgba c = tf.evaluate(plot.from_x(plot.lo.x + float(i) + 0.5f));
        draw->AddRectFilled(ImVec2(strip_lo.x + float(i), strip_lo.y),
                            ImVec2(strip_lo.x + float(i + 1), strip_lo.y + 14.f),
                            color_u32(c.rgb()));
    }
    // What lies under the mouse: the value, its histogram bin's count, the opacity.
    if (hovered) {
        float value = plot.from_x(mouse.x);
        int bin = histogram.bin_of(value);
        ImGui::Text("value %.4g   count %llu   opacity %.3f", value,
                    (unsigned long long)(bin >= 0 ? histogram.count(bin) : 0),
                    tf.evaluate(value).a);
    } else {
        ImGui::TextDisabled("left click: add or grab, drag: move, right click: delete");
    }

    if (std::optional<int> selected = tf_editor_.selected();
        selected && *selected < int(points.size())) {
        // A copy: moving the point replaces the function's points.
        const ControlPoint p = points[*selected];
        bool end = *selected == 0 || *selected == int(points.size()) - 1;
        ImGui::Text("point %d%s", *selected, end ? " (an end: its value is fixed)" : "");
        // Typed numbers follow the rules of a drag (inner values between the neighbours).
        TfPosition typed{p.value, p.color.a};
        ImGui::BeginDisabled(end);
        bool changed = ImGui::InputFloat("value", &typed.value, 0.f, 0.f, "%.4g",
                                         ImGuiInputTextFlags_EnterReturnsTrue);
        ImGui::EndDisabled();
        changed |= ImGui::SliderFloat("opacity", &typed.opacity, 0.f, 1.f, "%.3f",
                                      ImGuiSliderFlags_AlwaysClamp);
        record_region("point_opacity");
        if (changed) tf_editor_.move_selected(tf, typed);
        Rgb color = p.color.rgb();
        if (ImGui::ColorEdit3("colour", &color.r)) tf_editor_.set_color(tf, color);
    }

    // The box shows the preset the function is now ("custom" once edited); choosing one
    // applies it.
    const DataDrivenPresets& data_driven = loader_.open()->presets;
    const auto presets = transfer_function_presets(data_driven, value_range());
    std::string active = active_preset(tf, presets);
    if (ImGui::BeginCombo("preset", active.c_str())) {
        for (const auto& preset : presets)
            if (ImGui::Selectable(preset.name.c_str(), preset.name == active)) {
                tf = preset.function;
                tf_editor_.select(std::nullopt);
            }
        ImGui::EndCombo();
    }
    ImGui::SameLine();
    if (ImGui::Button("Boundaries")) {
        tf = data_driven.boundaries;
        tf_editor_.select(std::nullopt);
    }
}

void ViewerApp::draw_transfer_function_2d_panel() {
    if (!loader_.open()) return;
    TransferFunction2D& tf = scene_.transfer_function_2d;
    const JointHistogram& joint = loader_.open()->joint_histogram;
    float max_gradient = std::max(joint.max_gradient(), 1e-6f);
    if (scene_.mode != RenderMode::TransferFunction2D)
        ImGui::TextColored(ImVec4(1.f, 0.8f, 0.3f, 1.f),
                           "Shown in the 2D TF mode (Raycaster panel)");
    ImGui::Dummy(ImVec2(0.f, ImGui::GetTextLineHeight()));  // the y axis title
    PlotFrame plot = plot_area("tf2d_plot", 240.f, value_range(), {0.f, max_gradient});
    record_region("tf2d");
    bool hovered = ImGui::IsItemHovered();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddImage(joint_histogram_texture_.imgui_id(), plot.lo, plot.hi);

    const std::vector<TriangleWidget>& widgets = tf.widgets();
    for (int i = 0; i < int(widgets.size()); ++i) {
        const TriangleWidget& w = widgets[i];
        ImVec2 apex(plot.to_x(w.base), plot.to_y(0.f));
        ImVec2 left(plot.to_x(w.base - w.radius), plot.to_y(max_gradient));
        ImVec2 right(plot.to_x(w.base + w.radius), plot.to_y(max_gradient));
        bool selected = tf2d_editor_->selected() == i;
        draw->PushClipRect(plot.lo, plot.hi, true);
        draw->AddTriangleFilled(apex, right, left,
                                color_u32(w.color, 0.25f + 0.5f * w.opacity));
        ImU32 outline =
            selected ? IM_COL32(255, 200, 0, 255) : IM_COL32(255, 255, 255, 200);
        draw->AddTriangle(apex, right, left, outline, selected ? 2.5f : 1.f);
        // The gradient range the widget covers.
        for (float g : {w.gradient_min, std::min(w.gradient_max, max_gradient)}) {
            float half = w.radius * g / max_gradient;
            draw->AddLine(ImVec2(plot.to_x(w.base - half), plot.to_y(g)),
                          ImVec2(plot.to_x(w.base + half), plot.to_y(g)), outline, 1.f);
        }
        draw->PopClipRect();
        draw->AddCircleFilled(apex, kHandleRadius, outline);
        draw->AddCircleFilled(right, kHandleRadius, outline);
    }

    ImVec2 mouse = ImGui::GetIO().MousePos;
    Tf2dPosition at{plot.from_x(mouse.x), plot.from_y(mouse.y)};
    Tf2dTolerance tolerance{plot.dx(kHandleRadius + 2.f), plot.dy(kHandleRadius + 2.f)};
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left) &&
        !tf2d_editor_->press(tf, at, tolerance) &&
        ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
        tf2d_editor_->add(tf, at.value);
    if (tf2d_editor_->grabbed()) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left))
            tf2d_editor_->drag(tf, at);
        else
            tf2d_editor_->release();
    }
    draw_axes(plot, "value", "|gradient|");
    // What lies under the mouse: value, gradient magnitude, the joint histogram's count
    // there and the function's opacity.
    if (hovered) {
        ValueRange values = joint.value_range();
        auto bin = [](float t, int bins) {
            return std::clamp(int(t * float(bins)), 0, bins - 1);
        };
        int v = bin((at.value - values.min) / std::max(values.max - values.min, 1e-12f),
                    joint.value_bins());
        int g = bin(at.gradient / max_gradient, joint.gradient_bins());
        ImGui::Text("value %.4g  |grad| %.4g  count %llu  opacity %.3f", at.value,
                    at.gradient, (unsigned long long)joint.count(v, g),
                    tf.evaluate(at.value, at.gradient, max_gradient).a);
    } else {
        ImGui::TextDisabled(
            "drag the apex to move, the top corner to widen; double click to add");
    }

    const auto presets = transfer_function_2d_presets(loader_.open()->presets);
    std::string active = active_preset(tf, presets);
    if (ImGui::BeginCombo("widget preset", active.c_str())) {
        for (const auto& preset : presets)
            if (ImGui::Selectable(preset.name.c_str(), preset.name == active))
                tf = preset.function;
        ImGui::EndCombo();
    }
    if (ImGui::Button("Add widget")) {
        ValueRange range = value_range();
        tf2d_editor_->add(tf, 0.5f * (range.min + range.max));
    }
    std::optional<int> selected = tf2d_editor_->selected();
    if (!selected || *selected >= int(widgets.size())) return;
    ImGui::SameLine();
    bool remove = ImGui::Button("Remove widget");
    record_region("remove_widget");
    if (remove) {
        tf2d_editor_->remove_selected(tf);
        return;
    }
    // The selected widget's numbers; edits that break no rule of TriangleWidget apply.
    TriangleWidget w = widgets[*selected];
    ValueRange range = value_range();
    ImGui::Text("widget %d of %zu", *selected + 1, widgets.size());
    bool changed = ImGui::SliderFloat("base", &w.base, range.min, range.max);
    changed |=
        ImGui::SliderFloat("radius", &w.radius, plot.dx(1.f), range.max - range.min);
    // The same numbers typed, for values a slider cannot hit.
    float typed[2] = {w.base, w.radius};
    if (ImGui::InputFloat2("base, radius", typed, "%.4g",
                           ImGuiInputTextFlags_EnterReturnsTrue)) {
        w.base = std::clamp(typed[0], range.min, range.max);
        w.radius = typed[1];
        changed = true;
    }
    float gmax = std::min(w.gradient_max, max_gradient);
    float gradient_floor = float(widget_parameter("gradient_min").bounds.lo);
    if (ImGui::DragFloatRange2("gradient range", &w.gradient_min, &gmax,
                               max_gradient / 200.f, gradient_floor, max_gradient)) {
        w.gradient_max = gmax >= max_gradient ? widgets[*selected].gradient_max : gmax;
        changed = true;
    }
    changed |= ImGui::ColorEdit3("widget colour", &w.color.r);
    changed |= parameter_slider("opacity", widget_parameter("opacity"), w.opacity);
    if (changed && w.radius > 0.f && w.gradient_min <= w.gradient_max) {
        std::vector<TriangleWidget> updated = widgets;
        updated[*selected] = w;
        tf = TransferFunction2D(std::move(updated));
    }
}

}  // namespace volvis::viewer
