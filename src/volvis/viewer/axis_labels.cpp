#include "volvis/viewer/axis_labels.h"

namespace volvis::viewer {

std::array<std::string, 3> orientation_axis_labels(
    const std::optional<Orientation>& orientation) {
    if (!orientation || !orientation->patient) return {"x", "y", "z"};
    const std::string code = anatomical_code(orientation->axes);
    return {code.substr(0, 1), code.substr(1, 1), code.substr(2, 1)};
}

}  // namespace volvis::viewer
