// VolumeLoader: the volume the viewer has open, and the one it is opening on a background
// thread (one at a time, so that the window stays responsive). A load that fails leaves
// the open volume as it was: the viewer keeps showing it, with the error. A large
// OME-Zarr store opens at a coarse level of its pyramid first (load_volume), and its
// full resolution then loads on the same thread while the coarse level is shown.
#pragma once

#include <future>
#include <memory>
#include <optional>
#include <string>

#include "volvis/viewer/loaded_volume.h"

namespace volvis::viewer {

class VolumeLoader {
  public:
    // Stores of more than `preview_voxels` voxels open at a preview level first.
    explicit VolumeLoader(std::uint64_t preview_voxels = kPreviewVoxels)
        : preview_voxels_(preview_voxels) {}
    // Starts opening `name` with load_volume; false, starting nothing, while another
    // load (or the full resolution of the open volume) is in progress.
    bool start(const std::string& name, const io::ReadOptions& options);
    bool loading() const { return loading_.valid() || refining_.valid(); }
    const std::string& loading_name() const { return loading_name_; }

    enum class Outcome { None, Opened, Refined, Failed };
    // Once a load in progress has finished: Opened, its volume now the open one; Refined,
    // the open volume's frames now its full resolution (LoadedVolume::full_resolution);
    // or Failed, with error() saying why and the open volume unchanged. None otherwise.
    Outcome poll();

    const std::optional<LoadedVolume>& open() const { return open_; }
    const std::string& error() const { return error_; }  // of the last failed load

  private:
    std::optional<LoadedVolume> open_;
    std::future<LoadedVolume> loading_;
    std::future<std::shared_ptr<FrameCache>> refining_;
    std::string loading_name_, error_;
    io::ReadOptions options_;  // of the load in progress
    std::uint64_t preview_voxels_;
};

}  // namespace volvis::viewer
