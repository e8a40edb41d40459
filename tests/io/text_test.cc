// Values in error messages are safe on a terminal: printable UTF-8 as it
// is, anything else as \xNN, cut at a character boundary.
#include "eocal/io/text.h"

#include <gtest/gtest.h>

#include <string>

#include "eocal/io/number.h"

namespace eocal::io {
namespace {

TEST(QuotedForMessage, PrintableUtf8IsShownAsItIs) {
  EXPECT_EQ(QuotedForMessage("north"), "'north'");
  EXPECT_EQ(QuotedForMessage("Z\xc3\xbcrich \xe5\x8c\x97\xe4\xba\xac \xf0\x9f\x9b\xa9"),
            "'Z\xc3\xbcrich \xe5\x8c\x97\xe4\xba\xac \xf0\x9f\x9b\xa9'");  // Zürich 北京 🛩
}

TEST(QuotedForMessage, ControlCharactersAndBytesThatAreNotUtf8AreEscaped) {
  EXPECT_EQ(QuotedForMessage("12\x95" "0"), "'12\\x950'");           // a Windows-1252 bullet
  EXPECT_EQ(QuotedForMessage("a\x01\x1b[31mb"), "'a\\x01\\x1b[31mb'");  // a terminal escape
  EXPECT_EQ(QuotedForMessage("\x7f"), "'\\x7f'");                    // DEL
  EXPECT_EQ(QuotedForMessage("\xc2\x85"), "'\\xc2\\x85'");           // U+0085, a C1 control
  EXPECT_EQ(QuotedForMessage("\xc0\xaf"), "'\\xc0\\xaf'");           // an overlong '/'
  EXPECT_EQ(QuotedForMessage("\xed\xa0\x80"), "'\\xed\\xa0\\x80'");  // a surrogate
  EXPECT_EQ(QuotedForMessage("\xe5\x8c"), "'\\xe5\\x8c'");           // a truncated character
}

TEST(QuotedForMessage, ALongValueIsCutAtACharacterNotInsideOne) {
  std::string value(39, 'a');
  value += "\xc3\xbc\xc3\xbc";  // two 2-byte characters: the 40th and 41st
  EXPECT_EQ(QuotedForMessage(value), "'" + std::string(39, 'a') + "\xc3\xbc...'");
  EXPECT_EQ(QuotedForMessage(std::string(40, 'a')), "'" + std::string(40, 'a') + "'");
}

TEST(WhyNotAFiniteNumber, TellsTextFromNonFiniteNumbers) {
  EXPECT_EQ(WhyNotAFiniteNumber(""), "a number is required");
  EXPECT_EQ(WhyNotAFiniteNumber("  "), "a number is required");
  EXPECT_EQ(WhyNotAFiniteNumber("east"), "a number is required");
  EXPECT_EQ(WhyNotAFiniteNumber("1.5x"), "a number is required");
  EXPECT_EQ(WhyNotAFiniteNumber("1,5"), "a number is required");
  EXPECT_EQ(WhyNotAFiniteNumber("nan"), "not a finite number");
  EXPECT_EQ(WhyNotAFiniteNumber("-inf"), "not a finite number");
  EXPECT_EQ(WhyNotAFiniteNumber("1e400"), "beyond the range of a double");
}

}  // namespace
}  // namespace eocal::io
