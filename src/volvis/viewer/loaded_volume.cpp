#include "volvis/viewer/loaded_volume.h"

#include "volvis/volume/finite_voxels.h"

namespace volvis::viewer {

LoadedVolume load_volume(const std::string& name, const io::ReadOptions& options) {
    Volume read = io::read_volume(name, options);
    make_voxels_finite(read);
    auto data = std::make_shared<const VolumeData>(std::move(read));
    const Volume& volume = data->volume();
    // The gradients are computed here, off the interface thread, rather than by the first
    // frame; the renderer reuses them.
    return {
        name, data, Histogram1D::of(volume, kHistogramBins),
        JointHistogram(volume, data->gradients(), kHistogramBins, kJointGradientBins)};
}

}  // namespace volvis::viewer
