// Shared by the tests of the VTK, MRC, MGH and HDF5 readers: big-endian bytes for
// hand-made files, the problem a reader reports, and the memory budget.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::testing {

// The bytes of `value` in the given byte order.
template <typename T>
std::string bytes_of(T value, bool big_endian) {
    std::string bytes(sizeof(T), '\0');
    std::memcpy(bytes.data(), &value, sizeof(T));
    if (big_endian) std::reverse(bytes.begin(), bytes.end());
    return bytes;
}

// The problem read_volume reports for `path`, without the "PATH: " it must start with.
inline std::string problem_of(const std::string& path,
                              const io::ReadOptions& options = {}) {
    try {
        io::read_volume(path, options);
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        return message.substr(std::min(message.size(), path.size() + 2));
    }
    return "(read without an error)";
}

// Refused under a budget one byte short of `bytes`, before the data is read, and read
// under the budget it just fits.
inline void expect_budget_honoured(const std::string& path, std::uint64_t bytes) {
    SCOPED_TRACE(path);
    io::ReadOptions options;
    options.max_memory = bytes - 1;
    EXPECT_EQ(problem_of(path, options), "volume needs " + std::to_string(bytes) +
                                             " bytes, more than the memory budget of " +
                                             std::to_string(bytes - 1) +
                                             " (see --max-memory)");
    options.max_memory = bytes;
    EXPECT_EQ(io::read_volume(path, options).byte_size(), bytes);
}

}  // namespace volvis::testing
