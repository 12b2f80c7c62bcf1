#include "volvis/io/hdf5_reply.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "volvis/util/error.h"

namespace volvis::io {
namespace {

const std::string kPath = "cells.h5";

// A reply laid out by hand as hdf5_reply.h documents it.
std::vector<std::byte> hand_made_reply(std::uint8_t stored, std::int64_t dx,
                                       std::int64_t dy, std::int64_t dz, float sx,
                                       float sy, float sz, const std::string& name) {
    std::vector<std::byte> reply(kHdf5ReplyBytes);
    std::size_t at = 4;  // after the payload's size
    auto put = [&](const void* value, std::size_t bytes) {
        std::memcpy(reply.data() + at, value, bytes);
        at += bytes;
    };
    put(&stored, 1);
    for (std::int64_t d : {dx, dy, dz}) put(&d, 8);
    for (float s : {sx, sy, sz}) put(&s, 4);
    put(name.data(), name.size());
    const auto size = std::uint32_t(at - 4);
    std::memcpy(reply.data(), &size, 4);
    return reply;
}

std::string problem_of_dataset(const std::vector<std::byte>& reply) {
    try {
        decode_hdf5_dataset(kPath, reply);
    } catch (const Error& e) {
        return std::string(e.what()).substr(kPath.size() + 2);
    }
    return "(decoded)";
}

TEST(Hdf5Reply, ADatasetIsLaidOutAsDocumentedAndDecoded) {
    Hdf5Dataset dataset;
    dataset.name = "/t00000/s00/0/cells";
    dataset.dims[0] = 12, dataset.dims[1] = 10, dataset.dims[2] = 8;
    dataset.stored = StoredType::Int16;  // the third StoredType: 2
    dataset.spacing[0] = 0.5f, dataset.spacing[1] = 1.f, dataset.spacing[2] = 2.5f;
    std::vector<std::byte> reply(kHdf5ReplyBytes);
    encode_hdf5_dataset(dataset, reply);
    const std::vector<std::byte> expected =
        hand_made_reply(2, 12, 10, 8, 0.5f, 1.f, 2.5f, "/t00000/s00/0/cells");
    EXPECT_EQ(reply, expected);
    EXPECT_EQ(decode_hdf5_dataset(kPath, expected), dataset);
}

TEST(Hdf5Reply, ADamagedDatasetReplyIsRefused) {
    std::vector<std::byte> zero(kHdf5ReplyBytes);
    EXPECT_EQ(
        problem_of_dataset(zero),
        "the process reading the file sent a damaged reply (0 bytes for a dataset)");
    std::vector<std::byte> huge = hand_made_reply(1, 4, 4, 4, 1, 1, 1, "/v");
    const std::uint32_t size = 0xffffffff;
    std::memcpy(huge.data(), &size, 4);
    EXPECT_EQ(problem_of_dataset(huge),
              "the process reading the file sent a damaged reply (4294967295 bytes "
              "promised in 8192)");
    EXPECT_EQ(
        problem_of_dataset(std::vector<std::byte>(3)),
        "the process reading the file sent a damaged reply (0 bytes promised in 3)");
    EXPECT_EQ(problem_of_dataset(hand_made_reply(10, 4, 4, 4, 1, 1, 1, "/v")),
              "element type 10 is unknown");
    EXPECT_EQ(problem_of_dataset(hand_made_reply(1, 4, 0, 4, 1, 1, 1, "/v")),
              "dimensions 4x0x4 must all be positive");
    EXPECT_EQ(problem_of_dataset(hand_made_reply(1, 4, 4, -9, 1, 1, 1, "/v")),
              "dimensions 4x4x-9 must all be positive");
    EXPECT_EQ(problem_of_dataset(
                  hand_made_reply(1, 4, std::int64_t(1) << 31, 4, 1, 1, 1, "/v")),
              "dimension 2147483648 is too large");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_EQ(problem_of_dataset(hand_made_reply(1, 4, 4, 4, 1, nan, 1, "/v")),
              "spacing nan is not a positive number");
    EXPECT_EQ(problem_of_dataset(hand_made_reply(1, 4, 4, 4, inf, 1, 1, "/v")),
              "spacing inf is not a positive number");
    EXPECT_EQ(problem_of_dataset(hand_made_reply(1, 4, 4, 4, 1, 1, -0.f, "/v")),
              "spacing -0 is not a positive number");
    EXPECT_EQ(problem_of_dataset(hand_made_reply(1, 4, 4, 4, 1, 1, 1, "")),
              "dataset name '' is not a path");
    EXPECT_EQ(problem_of_dataset(hand_made_reply(1, 4, 4, 4, 1, 1, 1, "v")),
              "dataset name 'v' is not a path");
    EXPECT_EQ(
        problem_of_dataset(hand_made_reply(1, 4, 4, 4, 1, 1, 1, std::string("/v\0w", 4))),
        "dataset name '/v?w' is not a path");
    EXPECT_EQ(problem_of_dataset(
                  hand_made_reply(1, 4, 4, 4, 1, 1, 1, "/" + std::string(4095, 'v'))),
              "dataset name of 4096 bytes is too long");
}

std::vector<std::byte> error_reply(const std::string& message) {
    std::vector<std::byte> reply(kHdf5ReplyBytes);
    encode_hdf5_error(message, reply);
    return reply;
}

std::string problem_of_error(const std::vector<std::byte>& reply) {
    try {
        return "(decoded) " + decode_hdf5_error(kPath, reply);
    } catch (const Error& e) {
        return std::string(e.what()).substr(kPath.size() + 2);
    }
}

TEST(Hdf5Reply, AnErrorMessageComesBackOnlyAsOneLineNamingTheFile) {
    EXPECT_EQ(problem_of_error(error_reply("cells.h5: holds no dataset")),
              "(decoded) cells.h5: holds no dataset");
    // The layout: the text's size, then the text.
    std::vector<std::byte> reply = error_reply("cells.h5: x");
    EXPECT_EQ(std::to_integer<int>(reply[0]), 11);
    EXPECT_EQ(std::to_integer<char>(reply[4 + 10]), 'x');
    EXPECT_EQ(problem_of_error(error_reply("other.h5: holds no dataset")),
              "the process reading the file sent a damaged message ('other.h5: holds no "
              "dataset')");
    EXPECT_EQ(
        problem_of_error(error_reply("cells.h5: two\nlines")),
        "the process reading the file sent a damaged message ('cells.h5: two?lines')");
    EXPECT_EQ(problem_of_error(error_reply("cells.h5: ")),
              "the process reading the file sent a damaged message ('cells.h5: ')");
    EXPECT_EQ(problem_of_error(std::vector<std::byte>(kHdf5ReplyBytes)),
              "the process reading the file sent a damaged message ('')");
    // A message too long for the reply is cut to it.
    std::string cut =
        problem_of_error(error_reply("cells.h5: " + std::string(9000, 'x')));
    EXPECT_EQ(cut, "(decoded) cells.h5: " + std::string(kHdf5ReplyBytes - 4 - 10, 'x'));
}

}  // namespace
}  // namespace volvis::io
