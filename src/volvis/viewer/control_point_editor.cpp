#include "volvis/viewer/control_point_editor.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace volvis::viewer {

std::optional<int> ControlPointEditor::pick(const TransferFunction1D& tf, TfPosition at,
                                            TfTolerance tolerance) const {
    std::optional<int> best;
    float best_distance = 0.f;
    const std::vector<ControlPoint>& points = tf.points();
    for (int i = 0; i < int(points.size()); ++i) {
        // Distance in units of the tolerance, so that 1 is the edge of the grab area.
        float dv = (points[i].value - at.value) / std::max(tolerance.value, 1e-30f);
        float da = (points[i].color.a - at.opacity) / std::max(tolerance.opacity, 1e-30f);
        float distance = dv * dv + da * da;
        if (distance <= 1.f && (!best || distance < best_distance))
            best = i, best_distance = distance;
    }
    return best;
}

bool ControlPointEditor::press(TransferFunction1D& tf, TfPosition at,
                               TfTolerance tolerance) {
    if (std::optional<int> hit = pick(tf, at, tolerance)) {
        selected_ = hit;
        grabbed_ = true;
        return true;
    }
    std::vector<ControlPoint> points = tf.points();
    auto same_value = [&](const ControlPoint& p) { return p.value == at.value; };
    if (!std::isfinite(at.value) || std::ranges::any_of(points, same_value)) return false;
    Rgba color = tf.evaluate(at.value);
    color.a = std::clamp(at.opacity, 0.f, 1.f);
    auto position = std::ranges::find_if(
        points, [&](const ControlPoint& p) { return p.value > at.value; });
    int index = int(position - points.begin());
    points.insert(position, ControlPoint{at.value, color});
    tf = TransferFunction1D(std::move(points));
    selected_ = index;
    grabbed_ = true;
    return true;
}

void ControlPointEditor::drag(TransferFunction1D& tf, TfPosition to) {
    if (grabbed_) move_selected(tf, to);
}

void ControlPointEditor::move_selected(TransferFunction1D& tf, TfPosition to) const {
    if (!selected_ || *selected_ >= int(tf.points().size())) return;
    std::vector<ControlPoint> points = tf.points();
    int i = *selected_, last = int(points.size()) - 1;
    ControlPoint& point = points[i];
    point.color.a = std::clamp(to.opacity, 0.f, 1.f);
    if (i > 0 && i < last) {
        // Strictly between the neighbours, so that values stay distinct and in order.
        float lo = std::nextafter(points[i - 1].value, points[i + 1].value);
        float hi = std::nextafter(points[i + 1].value, points[i - 1].value);
        if (lo <= hi) point.value = std::clamp(to.value, lo, hi);
    }
    tf = TransferFunction1D(std::move(points));
}

bool ControlPointEditor::remove(TransferFunction1D& tf, TfPosition at,
                                TfTolerance tolerance) {
    std::optional<int> hit = pick(tf, at, tolerance);
    int last = int(tf.points().size()) - 1;
    if (!hit || *hit == 0 || *hit == last) return false;
    std::vector<ControlPoint> points = tf.points();
    points.erase(points.begin() + *hit);
    tf = TransferFunction1D(std::move(points));
    if (selected_ == hit)
        selected_.reset();
    else if (selected_ && *selected_ > *hit)
        --*selected_;
    grabbed_ = false;
    return true;
}

void ControlPointEditor::set_color(TransferFunction1D& tf, Rgb color) const {
    if (!selected_ || *selected_ >= int(tf.points().size())) return;
    std::vector<ControlPoint> points = tf.points();
    Rgba& c = points[*selected_].color;
    c = {color.r, color.g, color.b, c.a};
    tf = TransferFunction1D(std::move(points));
}

}  // namespace volvis::viewer
