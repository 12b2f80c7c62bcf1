#include "volvis/viewer/volume_loader.h"

#include <chrono>
#include <new>

#include "volvis/util/error.h"

namespace volvis::viewer {

namespace {

template <typename T>
bool ready(const std::future<T>& future) {
    return future.valid() &&
           future.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

}  // namespace

bool VolumeLoader::start(const std::string& name, const io::ReadOptions& options) {
    if (loading()) return false;
    loading_name_ = name;
    options_ = options;
    loading_ = std::async(std::launch::async, [name, options, this] {
        return load_volume(name, options, preview_voxels_);
    });
    return true;
}

VolumeLoader::Outcome VolumeLoader::poll() {
    const bool refined = ready(refining_);
    if (!refined && !ready(loading_)) return Outcome::None;
    try {
        if (refined) {
            std::shared_ptr<FrameCache> full = refining_.get();
            // The preview level, coarser than the full resolution by more than 2x, is
            // what frames render from during a drag from now on.
            open_->coarse_frames = std::move(open_->frames);
            open_->frames = std::move(full);
            open_->full_resolution = true;
            return Outcome::Refined;
        }
        open_ = loading_.get();
        if (!open_->full_resolution)
            refining_ =
                std::async(std::launch::async, load_full_resolution, *open_, options_);
        return Outcome::Opened;
    } catch (const Error& e) {
        error_ = e.what();
    } catch (const std::bad_alloc&) {  // a volume within the budget, but not in memory
        error_ = str_cat(loading_name_, ": not enough memory to open it");
    }
    return Outcome::Failed;
}

}  // namespace volvis::viewer
