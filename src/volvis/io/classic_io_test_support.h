// Shared by the tests of the classic formats (AVS field, raw, Voreen and TU Wien .dat,
// slice stacks): hand-made bytes, volumes with known voxels, and checking one-line
// errors.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <string>

#include "volvis/util/error.h"
#include "volvis/volume/volume.h"

namespace volvis::testing::classic {

// Values as little- or big-endian 16-bit words.
inline std::string le16(std::initializer_list<int> values) {
    std::string bytes;
    for (int v : values) {
        bytes += char(v & 0xff);
        bytes += char((v >> 8) & 0xff);
    }
    return bytes;
}
inline std::string be16(std::initializer_list<int> values) {
    std::string bytes;
    for (int v : values) {
        bytes += char((v >> 8) & 0xff);
        bytes += char(v & 0xff);
    }
    return bytes;
}

// A 4x3x2 volume of `type` whose voxels all differ and reach far into the type's range
// (negative, fractional, above 255), with anisotropic spacing.
inline Volume known_volume(VoxelType type, Vec3f spacing = {0.5f, 1.25f, 3.3f}) {
    Volume volume({4, 3, 2}, type, spacing);
    visit_voxel_type(type, [&](auto t) {
        using T = decltype(t);
        for (std::size_t i = 0; i < volume.voxel_count(); ++i) {
            double v = std::is_same_v<T, std::uint8_t>    ? double(i * 11)
                       : std::is_same_v<T, std::uint16_t> ? double(i * 2801)
                       : std::is_same_v<T, std::int16_t>  ? double(i * 1303) - 20000.0
                                                          : double(i) * -0.37 + 1e-3;
            volume.data<T>()[i] = T(v);
        }
    });
    volume.update_range();
    return volume;
}

inline void expect_same_voxels(const Volume& got, const Volume& want) {
    EXPECT_EQ(got.dims(), want.dims());
    EXPECT_EQ(got.spacing(), want.spacing());
    ASSERT_EQ(got.byte_size(), want.byte_size());
    EXPECT_EQ(std::memcmp(got.bytes().data(), want.bytes().data(), got.byte_size()), 0);
    EXPECT_EQ(got.range().min, want.range().min);
    EXPECT_EQ(got.range().max, want.range().max);
}

// The message of the Error that `f` throws; fails the test if it throws none.
inline std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no Error thrown";
    return {};
}

// Passes if `message` is one line that names `file` and contains `problem`.
inline ::testing::AssertionResult names_file_and_problem(const std::string& message,
                                                         const std::string& file,
                                                         const std::string& problem) {
    if (message.find('\n') != std::string::npos)
        return ::testing::AssertionFailure() << "more than one line: " << message;
    if (message.find(file) == std::string::npos)
        return ::testing::AssertionFailure()
               << "does not name " << file << ": " << message;
    if (message.find(problem) == std::string::npos)
        return ::testing::AssertionFailure()
               << "does not say '" << problem << "': " << message;
    return ::testing::AssertionSuccess();
}

}  // namespace volvis::testing::classic
