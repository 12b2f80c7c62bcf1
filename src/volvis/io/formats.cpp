// The table of volume formats. Each format lives in its own file and adds its entry here.
#include "volvis/io/volume_io.h"

#include "volvis/io/metaimage.h"
#include "volvis/io/nrrd.h"

namespace volvis::io {

std::span<const VolumeFormat> volume_formats() {
    static const std::vector<VolumeFormat> formats = {
        {"NRRD", {".nrrd", ".nhdr"}, sniff_nrrd, read_nrrd, write_nrrd},
        {"MetaImage", {".mha", ".mhd"}, sniff_metaimage, read_metaimage, write_metaimage},
    };
    return formats;
}

}  // namespace volvis::io
