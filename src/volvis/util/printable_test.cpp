#include "volvis/util/printable.h"

#include <gtest/gtest.h>

namespace volvis {
namespace {

TEST(Printable, KeepsPrintableAsciiAndUtf8) {
    EXPECT_EQ(printable("head.nrrd: line 3"), "head.nrrd: line 3");
    EXPECT_EQ(printable("K\xc3\xb6pfe/\xe2\x82\xac.raw"),
              "K\xc3\xb6pfe/\xe2\x82\xac.raw");
    EXPECT_EQ(printable("\xf0\x9f\x98\x80"), "\xf0\x9f\x98\x80");
}

TEST(Printable, EscapesControlCharactersAndBrokenUtf8) {
    EXPECT_EQ(printable("a\nb\r\tc"), "a\\nb\\r\\tc");
    EXPECT_EQ(printable("\x1b[31mred"), "\\x1b[31mred");
    EXPECT_EQ(printable(std::string("nul\0end", 7)), "nul\\x00end");
    EXPECT_EQ(printable("\x7f"), "\\x7f");
    EXPECT_EQ(printable("\xff\xfe"), "\\xff\\xfe");           // never UTF-8
    EXPECT_EQ(printable("\xc3"), "\\xc3");                    // cut short
    EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");           // overlong '/'
    EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
    EXPECT_EQ(printable("\xc2\x9b"), "\\xc2\\x9b");           // C1 control: CSI
}

}  // namespace
}  // namespace volvis
