#include "volvis/viewer/loaded_volume.h"

#include "volvis/volume/finite_voxels.h"

namespace volvis::viewer {

LoadedVolume load_volume(const std::string& name, const io::ReadOptions& options) {
    Volume read = io::read_volume(name, options);
    make_voxels_finite(read);
    auto frames =
        std::make_shared<FrameCache>(std::make_shared<const Volume>(std::move(read)));
    const Volume& volume = frames->volume();
    // The gradients are computed here, off the interface thread, rather than by the first
    // frame; the renderer reuses them.
    const GradientField& gradients = frames->accelerator().prepare_gradients();
    DataDrivenPresets presets = data_driven_presets(volume);
    const ViewSettings view = opening_view(volume, presets.defaults.transfer_function);
    return {name,
            frames,
            Histogram1D::of(volume, kHistogramBins),
            JointHistogram(volume, gradients, kHistogramBins, kJointGradientBins),
            std::move(presets),
            view};
}

}  // namespace volvis::viewer
