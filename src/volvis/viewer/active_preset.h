// The name of the transfer-function preset a function is, for the preset box of the
// Transfer function panel: presets are fitted to the volume's value range, so a function is
// a preset if it equals that preset made for the range. Anything else (a preset edited,
// a function read from a scene) is "custom".
#pragma once

#include <string>

#include "volvis/transfer/transfer_function_1d.h"

namespace volvis::viewer {

inline constexpr const char* kCustomPreset = "custom";

std::string active_preset(const TransferFunction1D& function, ValueRange range);

}  // namespace volvis::viewer
