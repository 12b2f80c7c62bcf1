// LoadedVolume: a volume as the viewer holds it, with what its panels draw, all computed
// once when it is opened (on a background thread, so the window stays responsive).
#pragma once

#include <memory>
#include <string>

#include "volvis/io/volume_io.h"
#include "volvis/render/renderer.h"
#include "volvis/viewer/active_preset.h"
#include "volvis/viewer/joint_histogram.h"
#include "volvis/viewer/opening_view.h"
#include "volvis/volume/statistics.h"

namespace volvis::viewer {

struct LoadedVolume {
    std::string name;  // the path or builtin:NAME it was opened from
    // The volume and what its frames reuse; only the render worker's thread renders
    // with it once it is handed over.
    std::shared_ptr<FrameCache> frames;
    Histogram1D histogram;           // under the 1D transfer-function editor
    JointHistogram joint_histogram;  // under the 2D one
    DataDrivenPresets presets;       // the opening functions and the preset boxes'
    ViewSettings view;               // the opening view (opening_view.h)
};

// Bins of the editors' histograms.
constexpr int kHistogramBins = 256;
constexpr int kJointGradientBins = 128;

// Reads the volume (io::read_volume, so the same names and options as the other
// commands) and derives the histograms, gradients, data-driven presets and the view the
// opening transfer function shows the volume best from; throws Error
// as read_volume does.
LoadedVolume load_volume(const std::string& name, const io::ReadOptions& options);

}  // namespace volvis::viewer
