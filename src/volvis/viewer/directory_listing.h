// The entries of a folder as the Load panel's file browser lists them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace volvis::viewer {

struct DirectoryEntry {
    std::string name;
    bool folder = false;
    bool operator==(const DirectoryEntry&) const = default;
};

// ".." (unless `folder` is a root), then the sub-folders, then the files, each group
// sorted by name; names starting with '.' are left out. Throws Error naming the folder if
// it cannot be read.
std::vector<DirectoryEntry> list_directory(const std::filesystem::path& folder);

}  // namespace volvis::viewer
