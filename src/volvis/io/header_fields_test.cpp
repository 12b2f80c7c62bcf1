#include "volvis/io/header_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

namespace volvis::io {
namespace {

TEST(HeaderFields, ParsesWholeNumbersOnly) {
    EXPECT_EQ(parse_int("42"), 42);
    EXPECT_EQ(parse_int("+7"), 7);
    EXPECT_EQ(parse_int("-1"), -1);
    EXPECT_EQ(parse_int("4294967296"), 4294967296);
    EXPECT_FALSE(parse_int("99999999999999999999"));  // overflows 64 bits
    EXPECT_FALSE(parse_int("12abc"));
    EXPECT_FALSE(parse_int(""));
    EXPECT_FALSE(parse_int("+"));
    EXPECT_EQ(parse_double("0.25"), 0.25);
    EXPECT_EQ(parse_double("1e-3"), 1e-3);
    EXPECT_TRUE(std::isnan(*parse_double("nan")));
    EXPECT_FALSE(parse_double("1.5x"));
    EXPECT_FALSE(parse_double("x"));
}

TEST(HeaderFields, ExactFloatTextReadsBackToTheSameFloat) {
    for (float f : {0.1f, 1.f / 3.f, 3.3f, 1e-7f, 123456.78f, 0.9765625f}) {
        std::string text = exact_float_text(f);
        float back = float(*parse_double(text));
        EXPECT_EQ(std::memcmp(&back, &f, sizeof f), 0) << text;
    }
    EXPECT_EQ(exact_float_text(0.5f), "0.5");
}

TEST(HeaderFields, SplitsLinesAndWords) {
    std::string text = "one\r\ntwo  three\nlast";
    std::size_t pos = 0;
    EXPECT_EQ(next_line(text, &pos), "one");
    EXPECT_EQ(next_line(text, &pos), "two  three");
    EXPECT_FALSE(next_line(text, &pos));  // "last" has no newline
    EXPECT_EQ(pos, text.size() - 4);
    auto words = split_words(" \ttwo  three \r");
    ASSERT_EQ(words.size(), 2u);
    EXPECT_EQ(words[1], "three");
    EXPECT_EQ(trim(" \t x y \r\n"), "x y");
    EXPECT_EQ(lowercase("DataFile"), "datafile");
}

TEST(HeaderFields, QuotedExcerptIsShortAndPrintable) {
    EXPECT_EQ(quoted_excerpt("abc"), "'abc'");
    EXPECT_EQ(quoted_excerpt("a\nb\x01"), "'a?b?'");
    std::string excerpt = quoted_excerpt(std::string(1000, 'x'));
    EXPECT_LT(excerpt.size(), 50u);
    EXPECT_TRUE(excerpt.ends_with("...'"));
}

TEST(HeaderFields, PathBesideIsRelativeToTheHeadersFolder) {
    EXPECT_EQ(path_beside("/data/v.nhdr", "v.raw"), "/data/v.raw");
    EXPECT_EQ(path_beside("/data/v.nhdr", "sub/v.raw"), "/data/sub/v.raw");
    EXPECT_EQ(path_beside("/data/v.nhdr", "/elsewhere/v.raw"), "/elsewhere/v.raw");
    EXPECT_EQ(path_beside("v.nhdr", "v.raw"), "v.raw");
}

}  // namespace
}  // namespace volvis::io
