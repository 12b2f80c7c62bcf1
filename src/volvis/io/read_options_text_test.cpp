#include "volvis/io/read_options_text.h"

#include <gtest/gtest.h>

#include "volvis/util/error.h"

namespace volvis::io {
namespace {

std::string message_of(const ReadOptionsText& text) {
    try {
        parse_read_options(text);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(ReadOptionsText, DefaultsAreTheReadOptionsDefaults) {
    ReadOptions options = parse_read_options({});
    EXPECT_EQ(options.max_memory, kDefaultMaxMemory);
    EXPECT_FALSE(options.raw);
    EXPECT_FALSE(options.slice_stack);
}

TEST(ReadOptionsText, ParsesARawLayout) {
    ReadOptionsText text;
    text.raw_dims = "256x256";
    text.raw_type = "short";
    text.byte_order = "big";
    text.spacing = "1,1,2";
    text.header_bytes = 12;
    text.slice_stack = true;
    text.max_memory = "512M";
    text.series = "1.2.3";
    ReadOptions options = parse_read_options(text);
    ASSERT_TRUE(options.raw);
    EXPECT_EQ(options.raw->dims.x, 256);
    EXPECT_EQ(options.raw->dims.z, 0);
    EXPECT_EQ(options.raw->type, VoxelType::Int16);
    EXPECT_EQ(options.raw->byte_order, ByteOrder::Big);
    EXPECT_EQ(options.raw->spacing.z, 2.f);
    EXPECT_EQ(options.raw->header_bytes, 12u);
    EXPECT_TRUE(options.slice_stack);
    EXPECT_EQ(options.max_memory, std::uint64_t(512) << 20);
    EXPECT_EQ(options.series, "1.2.3");
}

TEST(ReadOptionsText, ErrorsNameTheOption) {
    ReadOptionsText text;
    text.byte_order = "big";
    EXPECT_EQ(message_of(text),
              "--byte-order: needs --raw-dims (it describes headerless data)");
    ReadOptionsText untyped;
    untyped.raw_dims = "4x4x4";
    EXPECT_EQ(message_of(untyped), "--raw-dims: needs --raw-type as well");
    text.raw_type = "uint8";
    text.raw_dims = "4x4";
    EXPECT_EQ(message_of(text).rfind("--raw-dims: '4x4' is malformed", 0), 0u);
    text.raw_dims = "4x4x4";
    text.spacing = "1,0,1";
    EXPECT_EQ(message_of(text),
              "--spacing: '1,0,1' must be three positive numbers X,Y,Z");
    ReadOptionsText memory;
    memory.max_memory = std::string(1, '0');
    EXPECT_EQ(message_of(memory).rfind("--max-memory: '0' is not a positive size", 0),
              0u);
    EXPECT_EQ(parse_byte_size("x", "64K"), 65536u);
    EXPECT_THROW(parse_byte_size("x", "99999999999T"), Error);
}

}  // namespace
}  // namespace volvis::io
