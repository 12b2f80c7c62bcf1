// Shared by the tests of the NRRD and MetaImage readers: compressing with zlib itself
// (not with the code under test), volumes with known voxels, and checking reader errors.
#pragma once

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <string>

#include "volvis/io/volume_io.h"
#include "volvis/util/error.h"

namespace volvis::testing {

// `data` compressed by zlib as a gzip (or zlib) stream.
inline std::string zlib_compress(const std::string& data, bool gzip) {
    z_stream stream{};
    EXPECT_EQ(
        deflateInit2(&stream, 9, Z_DEFLATED, gzip ? 15 + 16 : 15, 8, Z_DEFAULT_STRATEGY),
        Z_OK);
    std::string out(deflateBound(&stream, uLong(data.size())) + 32, '\0');
    stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    stream.avail_in = uInt(data.size());
    stream.next_out = reinterpret_cast<Bytef*>(out.data());
    stream.avail_out = uInt(out.size());
    EXPECT_EQ(deflate(&stream, Z_FINISH), Z_STREAM_END);
    out.resize(stream.total_out);
    deflateEnd(&stream);
    return out;
}

// A small volume whose voxels differ from each other and reach far into the type's range
// (negative, fractional, above 255), with anisotropic spacing.
inline Volume pattern_volume(VoxelType type) {
    Volume volume({5, 4, 3}, type, {0.5f, 1.25f, 3.3f});
    for (std::size_t i = 0; i < volume.voxel_count(); ++i) {
        visit_voxel_type(type, [&](auto t) {
            using T = decltype(t);
            double v = std::is_same_v<T, std::uint8_t>    ? double(i * 4)
                       : std::is_same_v<T, std::uint16_t> ? double(i * 1091)
                       : std::is_same_v<T, std::int16_t>  ? double(i * 547) - 30000.0
                                                          : double(i) * -0.37 + 1e-3;
            volume.data<T>()[i] = T(v);
        });
    }
    volume.update_range();
    return volume;
}

inline void expect_same_volume(const Volume& got, const Volume& want) {
    EXPECT_EQ(got.dims(), want.dims());
    EXPECT_EQ(got.type(), want.type());
    EXPECT_EQ(got.spacing(), want.spacing());
    ASSERT_EQ(got.byte_size(), want.byte_size());
    EXPECT_EQ(std::memcmp(got.bytes().data(), want.bytes().data(), got.byte_size()), 0);
    EXPECT_EQ(got.range().min, want.range().min);
    EXPECT_EQ(got.range().max, want.range().max);
}

inline io::ReadOptions with_max_memory(std::uint64_t bytes) {
    io::ReadOptions options;
    options.max_memory = bytes;
    return options;
}

inline io::WriteOptions gzip_option(bool gzip) {
    io::WriteOptions options;
    options.gzip = gzip;
    return options;
}

// Reading `path` throws one Error line that names `named` (the header or data file) and
// contains `problem`.
inline void expect_read_error(const std::string& path, const std::string& named,
                              const std::string& problem,
                              const io::ReadOptions& options = {}) {
    try {
        io::read_volume(path, options);
        ADD_FAILURE() << path << ": no error, expected '" << problem << "'";
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_NE(message.find(named), std::string::npos) << message;
        EXPECT_NE(message.find(problem), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

// A NRRD file of 2 x 2 x 1 uchar voxels 1, 2, 3, 4 behind an attached header with `fields`.
inline std::string tiny_nrrd(const std::string& fields,
                             const std::string& data = "\1\2\3\4") {
    return "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\n" + fields + "\n" + data;
}

// A 2 x 2 x 1 MET_UCHAR MetaImage header with `keys` before its ElementDataFile line.
inline std::string tiny_header(const std::string& keys,
                               const std::string& data_file = "LOCAL") {
    return "ObjectType = Image\nNDims = 3\nDimSize = 2 2 1\nElementType = MET_UCHAR\n" +
           keys + "ElementDataFile = " + data_file + "\n";
}

}  // namespace volvis::testing
