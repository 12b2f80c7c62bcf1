#include "volvis/viewer/triangle_widget_editor.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace volvis::viewer {

namespace {

bool near(Tf2dPosition a, float value, float gradient, Tf2dTolerance tolerance) {
    return std::abs(a.value - value) <= tolerance.value &&
           std::abs(a.gradient - gradient) <= tolerance.gradient;
}

}  // namespace

bool TriangleWidgetEditor::press(const TransferFunction2D& tf, Tf2dPosition at,
                                 Tf2dTolerance tolerance) {
    const std::vector<TriangleWidget>& widgets = tf.widgets();
    auto grab = [&](int index, Handle handle) {
        selected_ = index;
        grabbed_ = handle;
        grab_offset_ = widgets[index].base - at.value;
        return true;
    };
    for (int i = 0; i < int(widgets.size()); ++i)
        if (near(at, widgets[i].base + widgets[i].radius, max_gradient_, tolerance))
            return grab(i, Handle::Radius);
    for (int i = 0; i < int(widgets.size()); ++i)
        if (near(at, widgets[i].base, 0.f, tolerance)) return grab(i, Handle::Apex);
    for (int i = 0; i < int(widgets.size()); ++i) {
        const TriangleWidget& w = widgets[i];
        float half_width =
            max_gradient_ > 0.f ? w.radius * at.gradient / max_gradient_ : 0.f;
        if (at.gradient >= 0.f && at.gradient <= max_gradient_ &&
            std::abs(at.value - w.base) <= half_width)
            return grab(i, Handle::Body);
    }
    return false;
}

void TriangleWidgetEditor::drag(TransferFunction2D& tf, Tf2dPosition to) {
    if (!grabbed_ || !selected_ || *selected_ >= int(tf.widgets().size())) return;
    std::vector<TriangleWidget> widgets = tf.widgets();
    TriangleWidget& w = widgets[*selected_];
    switch (*grabbed_) {
        case Handle::Apex:
            w.base = std::clamp(to.value, range_.min, range_.max);
            break;
        case Handle::Body:
            w.base = std::clamp(to.value + grab_offset_, range_.min, range_.max);
            break;
        case Handle::Radius: {
            // Never zero: a widget must keep a positive radius.
            float smallest = std::max(1e-4f * (range_.max - range_.min), 1e-6f);
            w.radius = std::max(std::abs(to.value - w.base), smallest);
            break;
        }
    }
    tf = TransferFunction2D(std::move(widgets));
}

void TriangleWidgetEditor::add(TransferFunction2D& tf, float base) {
    std::vector<TriangleWidget> widgets = tf.widgets();
    TriangleWidget w;
    w.base = std::clamp(base, range_.min, range_.max);
    w.radius = std::max(0.1f * (range_.max - range_.min), 1e-6f);
    w.opacity = 0.3f;
    widgets.push_back(w);
    tf = TransferFunction2D(std::move(widgets));
    selected_ = int(tf.widgets().size()) - 1;
}

void TriangleWidgetEditor::remove_selected(TransferFunction2D& tf) {
    if (!selected_ || *selected_ >= int(tf.widgets().size())) return;
    std::vector<TriangleWidget> widgets = tf.widgets();
    widgets.erase(widgets.begin() + *selected_);
    tf = TransferFunction2D(std::move(widgets));
    selected_.reset();
    grabbed_.reset();
}

}  // namespace volvis::viewer
