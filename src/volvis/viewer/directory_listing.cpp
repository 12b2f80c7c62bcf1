#include "volvis/viewer/directory_listing.h"

#include <algorithm>
#include <system_error>

#include "volvis/util/error.h"

namespace volvis::viewer {

std::vector<DirectoryEntry> list_directory(const std::filesystem::path& folder) {
    namespace fs = std::filesystem;
    std::error_code error;
    fs::directory_iterator it(folder, fs::directory_options::skip_permission_denied,
                              error);
    if (error) throw Error(folder.string(), error.message());
    std::vector<DirectoryEntry> entries;
    for (const fs::directory_entry& entry : it) {
        std::string name = entry.path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        std::error_code ignored;  // a dangling link lists as a file
        entries.push_back({name, entry.is_directory(ignored)});
    }
    std::ranges::sort(entries, [](const DirectoryEntry& a, const DirectoryEntry& b) {
        if (a.folder != b.folder) return a.folder;
        return a.name < b.name;
    });
    fs::path absolute = fs::absolute(folder, error).lexically_normal();
    if (!error && absolute != absolute.root_path())
        entries.insert(entries.begin(), {"..", true});
    return entries;
}

}  // namespace volvis::viewer
