#include "eocal/io/csv_row.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "eocal/io/number.h"
#include "testing/input_error.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;

// CsvRow::Number is ParseFiniteDouble (whose fast path takes a plain
// number alone) with the message: the two must agree on every field,
// values and refusals alike.
TEST(CsvRow, NumberAgreesWithParseFiniteDoubleOnEveryKindOfField) {
  const std::string path = "m.csv";
  const std::vector<std::string> columns = {"v"};
  CsvRow row(path, columns);
  for (const std::string field :
       {"1.5", " 1.5 ", "\t2", "+2", "-0.25e1", ".5", "1e-3", "44.913387664401256", "-0", "1e308", "4.9e-324", "",
        "  ", "nan", "NaN", "-nan", "inf", "-Inf", "infinity", "1e400", "1.2.3", "12abc", "0x10", "++1", "- 1",
        "e5", "1 ", " +", "+"}) {
    row.Assign(field, 7);
    const std::optional<double> expected = ParseFiniteDouble(field);
    if (expected) {
      EXPECT_EQ(row.Number(0), *expected) << "'" << field << "'";
    } else {
      EXPECT_THAT(InputErrorOf([&] { row.Number(0); }),
                  HasSubstr("m.csv:7:1: column 'v' value '" + field + "': " + std::string(WhyNotAFiniteNumber(field))))
          << "'" << field << "'";
    }
  }
}

// A row without quotes, against the plain definition (every comma ends a
// field, blanks and all other bytes kept), on random rows with commas next
// to each other and at both ends, blanks, tabs and multi-byte characters.
TEST(CsvRow, ARowWithoutQuotesSplitsAtEveryCommaAsTheDefinitionSays) {
  const std::string path = "m.csv";
  std::mt19937 rng(7);
  const std::vector<std::string> pieces = {",", ",", ",", "a", "7", ".", " ", "\t", "\xC3\xA9", "-", "e", "\x7F"};
  std::uniform_int_distribution<std::size_t> pick(0, pieces.size() - 1), length(0, 40);
  for (int trial = 0; trial < 20000; ++trial) {
    std::string line;
    for (std::size_t k = length(rng); k > 0; --k) line += pieces[pick(rng)];
    std::vector<std::string_view> expected;
    std::vector<std::size_t> starts;
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      starts.push_back(start);
      expected.push_back(std::string_view(line).substr(start, comma == std::string::npos ? std::string::npos
                                                                                            : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const std::vector<std::string> columns(expected.size(), "c");
    CsvRow row(path, columns);
    row.Assign(line, 3);
    ASSERT_EQ(row.size(), expected.size()) << "'" << line << "'";
    for (std::size_t c = 0; c < expected.size(); ++c) {
      ASSERT_EQ(row.field(static_cast<int>(c)), expected[c]) << "'" << line << "' field " << c;
      ASSERT_EQ(row.TextColumnOf(static_cast<int>(c)), TextColumn(line, starts[c])) << "'" << line << "'";
    }
  }
}

TEST(CsvRow, SplitsQuotedFieldsAndNamesWhereQuotingBreaks) {
  const std::string path = "m.csv";
  const std::vector<std::string> columns = {"a", "b", "c"};
  CsvRow row(path, columns);
  row.Assign("x, \"y, \"\"z\"\"\" ,3", 4);
  EXPECT_EQ(row.field(0), "x");
  EXPECT_EQ(row.field(1), "y, \"z\"");
  EXPECT_EQ(row.Number(2), 3.0);
  EXPECT_EQ(row.TextColumnOf(2), 16u);
  EXPECT_THAT(InputErrorOf([&] { row.Assign("1,\"2,3", 5); }), HasSubstr("m.csv:5:3: unclosed quote"));
  EXPECT_THAT(InputErrorOf([&] { row.Assign("1,\"2\"x,3", 6); }),
              HasSubstr("m.csv:6:6: text after the closing quote of a field"));
  EXPECT_THAT(InputErrorOf([&] { row.Assign("1,2", 8); }),
              HasSubstr("m.csv:8: row has 2 fields but the header has 3"));
  row.Assign("1,2", 9, /*any_field_count=*/true);
  EXPECT_EQ(row.size(), 2u);
}

}  // namespace
}  // namespace eocal::io
