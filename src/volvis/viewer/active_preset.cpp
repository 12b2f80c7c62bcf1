#include "volvis/viewer/active_preset.h"

namespace volvis::viewer {

std::string active_preset(const TransferFunction1D& function, ValueRange range) {
    for (std::string_view name : transfer_function_preset_names())
        if (transfer_function_preset(name, range) == function) return std::string(name);
    return kCustomPreset;
}

}  // namespace volvis::viewer
