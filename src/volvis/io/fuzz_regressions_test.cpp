// Every file in fuzz/regressions/ (inputs the fuzzers found and hand-made hostile ones)
// must be read, or refused with volvis::Error naming the file in one line, never crash:
// the sanitizer build runs this too. Volume files go through io::read_volume, as the
// volume fuzz targets call it; .json files through the scene and transfer-function
// readers, as the scene_json target calls them. The outcome of each is printed, for
// docs/robustness.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "test_support.h"
#include "volvis/io/volume_io.h"
#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> regression_inputs(bool json) {
    std::vector<fs::path> files;
    for (const auto& entry :
         fs::directory_iterator(VOLVIS_SOURCE_DIR "/fuzz/regressions"))
        if ((entry.path().extension() == ".json") == json) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// Runs `read` on the file and prints what it gave: `read`'s own line, or the error,
// which must be one line that starts with the file's path.
void expect_read_or_refused(const fs::path& file,
                            const std::function<std::string(const std::string&)>& read) {
    SCOPED_TRACE(file.filename().string());
    std::string path = file.string();
    try {
        std::printf("%s: %s\n", file.filename().c_str(), read(path).c_str());
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        std::printf(
            "%s\n",
            message.substr(path.size() - file.filename().string().size()).c_str());
    }
}

TEST(FuzzRegressions, EachVolumeIsReadOrRefusedWithAnError) {
    std::vector<fs::path> files = regression_inputs(false);
    ASSERT_GE(files.size(), 20u);
    ReadOptions options;
    options.max_memory = std::uint64_t(64) << 20;  // as in the fuzz targets
    auto read = [&](const std::string& path) {
        Volume v = read_volume(path, options);
        return str_cat("read, ", v.dims().x, "x", v.dims().y, "x", v.dims().z);
    };
    for (const fs::path& file : files) {
        if (file.extension() != ".dcm") {
            expect_read_or_refused(file, read);
            continue;
        }
        // A DICOM file is read with the other files of its series in its folder, so each
        // is read alone, in a folder of its own, as the dicom fuzz target reads its input.
        testing::ScratchDir alone;
        fs::path copy = alone.path() / file.filename();
        fs::copy_file(file, copy);
        expect_read_or_refused(copy, read);
    }
}

TEST(FuzzRegressions, EachSceneFileIsReadOrRefusedWithAnError) {
    std::vector<fs::path> files = regression_inputs(true);
    ASSERT_FALSE(files.empty());
    for (const fs::path& file : files) {
        expect_read_or_refused(file, [](const std::string& path) {
            read_scene_file(path);
            return std::string("read as a scene");
        });
        expect_read_or_refused(file, [](const std::string& path) {
            read_transfer_function_file(path);
            return std::string("read as a transfer function");
        });
    }
}

}  // namespace
}  // namespace volvis::io
