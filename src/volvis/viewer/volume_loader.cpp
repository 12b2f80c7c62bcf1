#include "volvis/viewer/volume_loader.h"

#include <chrono>
#include <new>

#include "volvis/util/error.h"

namespace volvis::viewer {

bool VolumeLoader::start(const std::string& name, const io::ReadOptions& options) {
    if (loading()) return false;
    loading_name_ = name;
    loading_ = std::async(std::launch::async, load_volume, name, options);
    return true;
}

VolumeLoader::Outcome VolumeLoader::poll() {
    if (!loading() ||
        loading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return Outcome::None;
    try {
        open_ = loading_.get();
        return Outcome::Opened;
    } catch (const Error& e) {
        error_ = e.what();
    } catch (const std::bad_alloc&) {  // a volume within the budget, but not in memory
        error_ = str_cat(loading_name_, ": not enough memory to open it");
    }
    return Outcome::Failed;
}

}  // namespace volvis::viewer
