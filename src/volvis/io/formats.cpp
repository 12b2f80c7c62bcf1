// The table of volume formats. Each format lives in its own file and adds its entry here.
#include "volvis/io/volume_io.h"

namespace volvis::io {

std::span<const VolumeFormat> volume_formats() {
    static const std::vector<VolumeFormat> formats = {
    };
    return formats;
}

}  // namespace volvis::io
