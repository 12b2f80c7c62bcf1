// Numbered slice stacks: one headerless file per z slice, named NAME.1 ... NAME.N
// (CThead). The stack is named by its folder (which must hold one such NAME), by NAME
// without a number (e.g. CThead/CThead), or by any one of its slices (CThead/CThead.1).
// Slices are ordered by their number, not their name, and the numbers must run without
// gaps. options.raw gives the slice layout: dims x and y, and z = the number of slices to
// read from the first (0: all).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "volvis/io/volume_io.h"

namespace volvis::io {

// The slice files of the stack `path` names, in slice order; throws Error if there are
// none or the numbering has a gap.
std::vector<std::filesystem::path> find_slices(const std::string& path);
Volume read_slice_stack(const std::string& path, const ReadOptions& options,
                        FileList* files = nullptr);

}  // namespace volvis::io
