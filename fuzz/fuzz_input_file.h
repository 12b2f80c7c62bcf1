// Shared by the fuzz targets: a private scratch folder in memory (/dev/shm when it exists)
// where each input is written as a file, since the readers take paths.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace volvis::fuzz {

// The scratch folder, created on first use and removed at exit.
const std::string& scratch_folder();

// Writes `size` bytes to `name` in the scratch folder and returns its path.
std::string write_input(const std::string& name, const std::uint8_t* data,
                        std::size_t size);

// Readers refuse volumes larger than this, so that no input can exhaust memory
// legitimately (libFuzzer's -rss_limit_mb is 2048 by default).
constexpr std::uint64_t kMaxMemory = std::uint64_t(64) << 20;

}  // namespace volvis::fuzz
