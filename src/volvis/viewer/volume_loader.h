// VolumeLoader: the volume the viewer has open, and the one it is opening on a background
// thread (one at a time, so that the window stays responsive). A load that fails leaves
// the open volume as it was: the viewer keeps showing it, with the error.
#pragma once

#include <future>
#include <optional>
#include <string>

#include "volvis/viewer/loaded_volume.h"

namespace volvis::viewer {

class VolumeLoader {
  public:
    // Starts opening `name` with load_volume; false, starting nothing, while another
    // load is in progress.
    bool start(const std::string& name, const io::ReadOptions& options);
    bool loading() const { return loading_.valid(); }
    const std::string& loading_name() const { return loading_name_; }

    enum class Outcome { None, Opened, Failed };
    // Once the load in progress has finished: Opened, its volume now the open one, or
    // Failed, with error() saying why and the open volume unchanged. None otherwise.
    Outcome poll();

    const std::optional<LoadedVolume>& open() const { return open_; }
    const std::string& error() const { return error_; }  // of the last failed load

  private:
    std::optional<LoadedVolume> open_;
    std::future<LoadedVolume> loading_;
    std::string loading_name_, error_;
};

}  // namespace volvis::viewer
