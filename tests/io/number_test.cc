#include "eocal/io/number.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

namespace eocal::io {
namespace {

TEST(FormatDouble, ShortestFormReadsBackBitForBit) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<std::uint64_t> bits;
  int checked = 0;
  while (checked < 100000) {
    const std::uint64_t b = bits(rng);
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::optional<double> back = ParseFiniteDouble(FormatDouble(x));
    ASSERT_TRUE(back.has_value()) << FormatDouble(x);
    ASSERT_EQ(std::memcmp(&*back, &x, sizeof x), 0) << FormatDouble(x);
    ++checked;
  }
}

TEST(FormatDouble, WritesShortDecimalsShort) {
  EXPECT_EQ(FormatDouble(0.206), "0.206");
  EXPECT_EQ(FormatDouble(-0.198), "-0.198");
  EXPECT_EQ(FormatDouble(155), "155");
  EXPECT_EQ(FormatDouble(44.9517639), "44.9517639");
}

TEST(ParseFiniteDouble, AcceptsPlainNumbersWithBlanksAndLeadingPlus) {
  EXPECT_EQ(ParseFiniteDouble(" 1.5 "), 1.5);
  EXPECT_EQ(ParseFiniteDouble("+2"), 2.0);
  EXPECT_EQ(ParseFiniteDouble("-0.25e1"), -2.5);
  EXPECT_EQ(ParseFiniteDouble(".5"), 0.5);
  EXPECT_EQ(ParseFiniteDouble("1e-3"), 1e-3);
}

TEST(ParseFiniteDouble, RejectsEmptyJunkNanInfAndOverflow) {
  for (const char* bad : {"", "  ", "nan", "NaN", "-nan", "inf", "-Inf", "infinity", "1e400",
                          "1.2.3", "12abc", "0x10", "1,5", "++1", "- 1", "e5"}) {
    EXPECT_FALSE(ParseFiniteDouble(bad).has_value()) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace eocal::io
