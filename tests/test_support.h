// Helpers shared by the tests: the shared datasets, scratch folders, and running the
// `volvis` command.
#pragma once

#include <filesystem>
#include <string>

#include "volvis/volume/volume.h"

namespace volvis::testing {

// Whether the tests run under AddressSanitizer, which holds memory of its own and runs
// the code several times slower: tests that measure memory or render gigabytes check it.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

// Path of a file in the shared datasets folder. If the folder is missing the calling test
// is skipped, except when the environment has CI=true, where it fails: CI must never pass
// by skipping the tests on real data.
std::string dataset_path(const std::string& relative);
bool datasets_available();
// The shared CT head: the slices CThead/CThead.*, 256 x 256 big-endian int16, voxels 1:1:2
// as the Stanford archive gives them.
Volume read_ct_head();

// A fresh empty folder, removed when the object goes out of scope.
class ScratchDir {
  public:
    ScratchDir();
    ~ScratchDir();
    const std::filesystem::path& path() const { return path_; }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

  private:
    std::filesystem::path path_;
};

struct CommandResult {
    int exit_code = 0;
    std::string out;  // stdout
    std::string err;  // stderr
};
// Runs the volvis binary with the given argument string (passed through the shell).
// Defined in run_volvis.cpp, which only the tests of the command link: a library test
// that calls it fails to link.
CommandResult run_volvis(const std::string& arguments);

// Writes bytes to a file, for hand-made test inputs.
void write_file(const std::string& path, const std::string& bytes);
std::string read_file(const std::string& path);

}  // namespace volvis::testing

// Use at the start of a test that needs the shared datasets.
#define VOLVIS_REQUIRE_DATASETS()                                              \
    do {                                                                       \
        if (!::volvis::testing::datasets_available()) {                        \
            const char* ci = std::getenv("CI");                                \
            if (ci && std::string(ci) == "true")                               \
                FAIL() << "shared datasets missing at " VOLVIS_DATASETS;       \
            else                                                               \
                GTEST_SKIP() << "shared datasets missing at " VOLVIS_DATASETS; \
        }                                                                      \
    } while (0)
