// Every file in fuzz/regressions/ (inputs the fuzzers found and hand-made hostile ones)
// must be read, or refused with volvis::Error, never crash: the sanitizer build runs this
// too. The message of each refusal is printed, for docs/robustness.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

std::vector<std::filesystem::path> regression_inputs() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry :
         std::filesystem::directory_iterator(VOLVIS_SOURCE_DIR "/fuzz/regressions"))
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(FuzzRegressions, EachInputIsReadOrRefusedWithAnError) {
    std::vector<std::filesystem::path> files = regression_inputs();
    ASSERT_FALSE(files.empty());
    ReadOptions options;
    options.max_memory = std::uint64_t(64) << 20;  // as in the fuzz targets
    for (const std::filesystem::path& file : files) {
        SCOPED_TRACE(file.filename().string());
        try {
            Volume volume = read_volume(file.string(), options);
            std::printf("%s: read, %dx%dx%d\n", file.filename().c_str(), volume.dims().x,
                        volume.dims().y, volume.dims().z);
        } catch (const Error& e) {
            std::printf("%s\n", e.what());
        }
    }
}

}  // namespace
}  // namespace volvis::io
