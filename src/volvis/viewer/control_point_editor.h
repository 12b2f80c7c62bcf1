// ControlPointEditor: the mouse rules of the 1D transfer-function editor, on a plot of
// opacity over data value. A left press on a point grabs it and one on empty space adds a
// point there; a drag moves the grabbed point (end points only vertically, inner points
// only between their neighbours); a right press deletes an inner point.
#pragma once

#include <optional>

#include "volvis/transfer/transfer_function_1d.h"
#include "volvis/util/color.h"

namespace volvis::viewer {

// A position in the plot, in data value and opacity.
struct TfPosition {
    float value = 0.f, opacity = 0.f;
};

// How far from a point a press may land and still grab it.
struct TfTolerance {
    float value = 0.f, opacity = 0.f;
};

class ControlPointEditor {
  public:
    // Grabs the point within `tolerance` of `at` (the nearest), or adds one there with the
    // colour the function has at that value. Returns false if nothing was grabbed or added
    // (a point with that exact value exists but lies outside the tolerance).
    bool press(TransferFunction1D& tf, TfPosition at, TfTolerance tolerance);
    // Moves the grabbed point towards `to`, within the rules; nothing if none is grabbed.
    void drag(TransferFunction1D& tf, TfPosition to);
    void release() { grabbed_ = false; }
    // Moves the selected point to `to` by the rules of a drag, grabbed or not (for a
    // typed value and opacity).
    void move_selected(TransferFunction1D& tf, TfPosition to) const;
    // Deletes the inner point within `tolerance` of `at`; end points stay. True if deleted.
    bool remove(TransferFunction1D& tf, TfPosition at, TfTolerance tolerance);

    // The point the colour picker edits: the last one grabbed or added.
    std::optional<int> selected() const { return selected_; }
    void select(std::optional<int> index) { selected_ = index; }
    bool dragging() const { return grabbed_; }
    void set_color(TransferFunction1D& tf, Rgb color) const;

  private:
    std::optional<int> pick(const TransferFunction1D& tf, TfPosition at,
                            TfTolerance tolerance) const;

    std::optional<int> selected_;
    bool grabbed_ = false;
};

}  // namespace volvis::viewer
