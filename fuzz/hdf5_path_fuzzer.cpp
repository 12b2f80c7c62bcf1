// libFuzzer target for the HDF5 reader's FILE:/DATASET names (split_hdf5_path in
// io/hdf5_layout.h), in-process: the input's first line is the path given, each further
// line the name of a file that exists. The split must give all of the path as the file,
// or a file that exists, ":" and a dataset that starts with '/' and make up the path;
// a path that is a file itself is not split.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "volvis/io/hdf5_layout.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> lines;
    for (std::size_t start = 0; start <= text.size();) {
        std::size_t end = std::min(text.find('\n', start), text.size());
        lines.emplace_back(text.substr(start, end - start));
        start = end + 1;
    }
    const std::string& path = lines[0];
    auto is_file = [&](const std::string& name) {
        return std::find(lines.begin() + 1, lines.end(), name) != lines.end();
    };
    const volvis::io::Hdf5Path split = volvis::io::split_hdf5_path(path, is_file);
    if (split.dataset.empty()
            ? split.file != path
            : is_file(path) || !is_file(split.file) || split.dataset[0] != '/' ||
                  split.file + ":" + split.dataset != path)
        std::abort();
    return 0;
}
