#include "volvis/viewer/loaded_volume.h"

namespace volvis::viewer {

LoadedVolume load_volume(const std::string& name, const io::ReadOptions& options) {
    auto data = std::make_shared<const VolumeData>(io::read_volume(name, options));
    const Volume& volume = data->volume();
    // The gradients are computed here, off the interface thread, rather than by the first
    // frame; the renderer reuses them.
    return {
        name, data, Histogram1D::of(volume, kHistogramBins),
        JointHistogram(volume, data->gradients(), kHistogramBins, kJointGradientBins)};
}

}  // namespace volvis::viewer
