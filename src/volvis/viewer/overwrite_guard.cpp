#include "volvis/viewer/overwrite_guard.h"

#include <filesystem>

#include "volvis/util/error.h"

namespace volvis::viewer {

bool OverwriteGuard::allow(const std::string& path) {
    std::error_code ec;
    bool confirmed = path == pending_;
    pending_.clear();
    if (confirmed || !std::filesystem::exists(path, ec)) return true;
    pending_ = path;
    warning_ = str_cat(path, " exists: save again to replace it");
    return false;
}

}  // namespace volvis::viewer
