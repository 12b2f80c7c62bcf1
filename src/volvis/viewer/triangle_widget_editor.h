// TriangleWidgetEditor: the mouse rules of the 2D transfer-function editor, on a plot of
// gradient magnitude (upwards, 0 to the volume's largest) over data value. Each triangle
// widget has an apex handle at (base, 0), which moves the whole widget along the value
// axis, and a radius handle at its top right corner (base + radius, largest gradient),
// which sets the radius. A press inside a triangle selects the widget and drags it by its
// base.
#pragma once

#include <optional>

#include "volvis/transfer/transfer_function_2d.h"
#include "volvis/volume/volume.h"

namespace volvis::viewer {

struct Tf2dPosition {
    float value = 0.f, gradient = 0.f;
};

struct Tf2dTolerance {
    float value = 0.f, gradient = 0.f;
};

class TriangleWidgetEditor {
  public:
    enum class Handle { Apex, Radius, Body };

    // `range` bounds the widgets' bases; `max_gradient` is the top of the plot.
    TriangleWidgetEditor(ValueRange range, float max_gradient)
        : range_(range), max_gradient_(max_gradient) {}

    // Grabs the handle within `tolerance` of `at` (radius handles first, as they lie on
    // top), else the widget whose triangle holds `at`. False if neither.
    bool press(const TransferFunction2D& tf, Tf2dPosition at, Tf2dTolerance tolerance);
    void drag(TransferFunction2D& tf, Tf2dPosition to);
    void release() { grabbed_.reset(); }

    // Adds a widget centred on `base` with a radius of a tenth of the range, selects it.
    void add(TransferFunction2D& tf, float base);
    // Removes the selected widget, if any.
    void remove_selected(TransferFunction2D& tf);

    std::optional<int> selected() const { return selected_; }
    void select(std::optional<int> index) { selected_ = index; }
    std::optional<Handle> grabbed() const { return grabbed_; }

  private:
    ValueRange range_;
    float max_gradient_;
    std::optional<int> selected_;
    std::optional<Handle> grabbed_;
    float grab_offset_ = 0.f;  // base minus the value where the body was grabbed
};

}  // namespace volvis::viewer
