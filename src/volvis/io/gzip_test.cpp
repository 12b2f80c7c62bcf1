#include "volvis/io/gzip.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <sstream>
#include <string>
#include <vector>

#include "volvis/io/nrrd_mha_test_support.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::zlib_compress;

std::string sample_text() {
    std::string text;
    for (int i = 0; i < 20000; ++i) text += char('a' + (i * 7 + i / 13) % 26);
    return text;
}

// Inflates `compressed` into exactly `size` bytes.
std::string inflate_string(const std::string& compressed, std::size_t size,
                           std::uint64_t max_input = UINT64_MAX) {
    std::istringstream in(compressed);
    std::string out(size, '\0');
    inflate_exact(in, "data.gz",
                  std::span(reinterpret_cast<std::byte*>(out.data()), out.size()),
                  max_input);
    return out;
}

std::string inflate_error(const std::string& compressed, std::size_t size,
                          std::uint64_t max_input = UINT64_MAX) {
    try {
        inflate_string(compressed, size, max_input);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(Gzip, InflatesGzipAndZlibStreams) {
    std::string text = sample_text();
    EXPECT_EQ(inflate_string(zlib_compress(text, true), text.size()), text);
    EXPECT_EQ(inflate_string(zlib_compress(text, false), text.size()), text);
}

TEST(Gzip, JoinsConcatenatedGzipMembers) {
    std::string text = sample_text();
    std::string half = text.substr(0, 7000);
    std::string rest = text.substr(7000);
    EXPECT_EQ(inflate_string(zlib_compress(half, true) + zlib_compress(rest, true),
                             text.size()),
              text);
}

TEST(Gzip, IgnoresBytesAfterTheStreamAndHonoursTheInputLimit) {
    std::string text = sample_text();
    std::string stream = zlib_compress(text, false);
    EXPECT_EQ(inflate_string(stream + "trailing", text.size()), text);
    EXPECT_EQ(inflate_string(stream, text.size(), stream.size()), text);
    std::string error = inflate_error(stream, text.size(), stream.size() - 1);
    EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

TEST(Gzip, RejectsTruncatedStreams) {
    std::string text = sample_text();
    std::string stream = zlib_compress(text, true);
    std::string error = inflate_error(stream.substr(0, stream.size() / 2), text.size());
    EXPECT_NE(error.find("data.gz: truncated: compressed data ends after"),
              std::string::npos)
        << error;
    // All voxels present but the gzip trailer (CRC and length) cut off.
    error = inflate_error(stream.substr(0, stream.size() - 8), text.size());
    EXPECT_NE(error.find("truncated"), std::string::npos) << error;
    // The stream is complete but holds fewer bytes than promised.
    error = inflate_error(stream, text.size() + 1);
    EXPECT_NE(error.find("ends after 20000 of 20001 bytes"), std::string::npos) << error;
}

TEST(Gzip, RejectsCorruptStreams) {
    std::string error = inflate_error("this is not compressed data at all", 10);
    EXPECT_NE(error.find("data.gz: corrupt compressed data"), std::string::npos) << error;
    std::string text = sample_text();
    std::string stream = zlib_compress(text, true);
    stream[stream.size() - 6] ^= 0x55;  // inside the CRC of the gzip trailer
    error = inflate_error(stream, text.size());
    EXPECT_NE(error.find("corrupt compressed data"), std::string::npos) << error;
}

TEST(Gzip, StopsAtTheFirstByteBeyondThePromisedSize) {
    // 64 MiB of zeros compress to about 64 KiB: a "zip bomb" for a 1000-byte promise.
    std::string bomb = zlib_compress(std::string(64 << 20, '\0'), true);
    std::string error = inflate_error(bomb, 1000);
    EXPECT_NE(error.find("expands beyond the 1000 bytes"), std::string::npos) << error;
}

TEST(Gzip, MaxInflatedSizeBoundsTheBestCompression) {
    std::string zeros(16 << 20, '\0');
    std::string stream = zlib_compress(zeros, true);
    EXPECT_GE(max_inflated_size(stream.size()), zeros.size());
    EXPECT_LT(max_inflated_size(stream.size()), zeros.size() * 2);
    EXPECT_EQ(max_inflated_size(UINT64_MAX / 2), UINT64_MAX);
}

TEST(Gzip, WriteDeflatedMakesStreamsThatZlibReads) {
    std::string text = sample_text();
    for (Container container : {Container::Gzip, Container::Zlib}) {
        std::ostringstream sink;
        write_deflated(sink, container, [&](std::ostream& out) {
            for (std::size_t at = 0; at < text.size(); at += 777)
                out << text.substr(at, 777);
        });
        ASSERT_TRUE(sink);
        std::string stream = sink.str();
        EXPECT_LT(stream.size(), text.size());
        if (container == Container::Gzip) {
            ASSERT_GE(stream.size(), 2u);
            EXPECT_EQ(std::uint8_t(stream[0]), 0x1f);
            EXPECT_EQ(std::uint8_t(stream[1]), 0x8b);
        }
        // Decoded by zlib directly, so the test does not trust inflate_exact.
        z_stream z{};
        ASSERT_EQ(inflateInit2(&z, 15 + 32), Z_OK);
        std::string out(text.size() + 1, '\0');
        z.next_in = reinterpret_cast<Bytef*>(stream.data());
        z.avail_in = uInt(stream.size());
        z.next_out = reinterpret_cast<Bytef*>(out.data());
        z.avail_out = uInt(out.size());
        EXPECT_EQ(inflate(&z, Z_FINISH), Z_STREAM_END);
        out.resize(z.total_out);
        inflateEnd(&z);
        EXPECT_EQ(out, text);
    }
}

}  // namespace
}  // namespace volvis::io
