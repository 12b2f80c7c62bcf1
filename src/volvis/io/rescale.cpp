#include "volvis/io/rescale.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace volvis::io {

bool Rescale::integral() const {
    return std::floor(slope) == slope && std::floor(intercept) == intercept;
}

VoxelType rescaled_type(double min, double max, bool integral) {
    using Limits = std::numeric_limits<std::int16_t>;
    if (integral && min >= Limits::min() && max <= Limits::max()) return VoxelType::Int16;
    return VoxelType::Float32;
}

}  // namespace volvis::io
