// messageLine(): library and file text made fit for a one-sentence error message.
#include <gtest/gtest.h>

#include "common/message_text.h"

namespace voltex {
namespace {

TEST(MessageLine, KeepsTheFirstNonBlankLine) {
    EXPECT_EQ(messageLine("\n  first line  \nsecond"), "first line");
    EXPECT_EQ(messageLine(" \t\r\n"), "");
    EXPECT_EQ(messageLine("plain"), "plain");
}

TEST(MessageLine, EscapesWhatIsNotPrintableAndKeepsUtf8) {
    EXPECT_EQ(messageLine("caf\xc3\xa9 \xe2\x82\xac"), "caf\xc3\xa9 \xe2\x82\xac");  // café €
    EXPECT_EQ(messageLine(std::string("VEC\xff\x01\x7f", 6)), "VEC\\xff\\x01\\x7f");
    EXPECT_EQ(messageLine("\xc3"), "\\xc3");              // cut off
    EXPECT_EQ(messageLine("\xc0\xaf"), "\\xc0\\xaf");     // overlong '/'
    EXPECT_EQ(messageLine("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
    EXPECT_EQ(messageLine(std::string("a\0b", 3)), "a\\x00b");
}

TEST(MessageLine, CutsALongLineAndSaysHowMuchIsLeft) {
    const std::string uri = "last read: '\"data:application/octet-stream;base64," + std::string(9000, 'A');
    const std::string shown = messageLine(uri);
    EXPECT_LE(shown.size(), 300u + 30u);
    EXPECT_EQ(shown.rfind("last read: '\"data:application/octet-stream;base64,AAAA", 0), 0u) << shown;
    EXPECT_NE(shown.find("... (" + std::to_string(uri.size() - 300) + " more bytes)"), std::string::npos) << shown;
    // Never inside an escape or a UTF-8 sequence.
    EXPECT_EQ(messageLine("ab\xc3\xa9", 3), "ab... (2 more bytes)");
    EXPECT_EQ(messageLine("ab\x01", 4), "ab... (1 more byte)");
}

}  // namespace
}  // namespace voltex

namespace voltex {
namespace {

TEST(MessageText, IsUtf8AcceptsWhatJsonCanHoldOnly) {
    EXPECT_TRUE(isUtf8(""));
    EXPECT_TRUE(isUtf8("plain/path.gltf"));
    EXPECT_TRUE(isUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"));  // 2, 3 and 4 bytes
    EXPECT_FALSE(isUtf8("caf\xe9.gltf"));                              // Latin-1
    EXPECT_FALSE(isUtf8("\xc3"));                                       // cut off
    EXPECT_FALSE(isUtf8("\xc0\xaf"));                                   // overlong
    EXPECT_FALSE(isUtf8("\xed\xa0\x80"));                               // a surrogate
    EXPECT_FALSE(isUtf8("\x80"));                                       // a stray continuation
}

}  // namespace
}  // namespace voltex
