#include "eocal/io/csv_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eocal/geo/input_error.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

TEST(CsvReader, SkipsCommentsBlankLinesByteOrderMarkAndCarriageReturns) {
  TempDir dir;
  const std::string p = dir.Write("a.csv",
                                  "\xEF\xBB\xBF# made by hand\r\n"
                                  "\r\n"
                                  "a,b\r\n"
                                  "# a comment between rows\r\n"
                                  "1,2\r\n"
                                  "   \r\n"
                                  "3,4");  // no final line end
  CsvReader csv(p);
  ASSERT_EQ(csv.columns(), (std::vector<std::string>{"a", "b"}));
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.line_number(), 5u);
  EXPECT_EQ(csv.Number(0), 1.0);
  EXPECT_EQ(csv.row_text(), "1,2");
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.line_number(), 7u);
  EXPECT_EQ(csv.Number(1), 4.0);
  EXPECT_FALSE(csv.Next());
}

TEST(CsvReader, NextRowTextGivesTheRowsAsWrittenForARowOfTheCallersOwnToSplit) {
  // The way io::GeolocateFile reads: the reader finds the rows, a CsvRow of
  // the caller's splits them (on another thread), with the same messages.
  TempDir dir;
  const std::string p = dir.Write("a.csv", "a,b\n# note\n1,\"x, y\"\n\n3\n");
  CsvReader csv(p);
  CsvRow row(csv.path(), csv.columns());
  ASSERT_TRUE(csv.NextRowText());
  EXPECT_EQ(csv.line_number(), 3u);
  EXPECT_EQ(csv.row_text(), "1,\"x, y\"");
  const std::string first(csv.row_text());
  row.Assign(first, csv.line_number());
  EXPECT_EQ(row.Number(0), 1.0);
  EXPECT_EQ(row.field(1), "x, y");
  ASSERT_TRUE(csv.NextRowText());
  EXPECT_EQ(csv.line_number(), 5u);
  const std::string second(csv.row_text());
  EXPECT_THAT(InputErrorOf([&] { row.Assign(second, csv.line_number()); }),
              HasSubstr(p + ":5: row has 1 fields but the header has 2"));
  EXPECT_FALSE(csv.NextRowText());
}

TEST(CsvReader, SaysHowFarThroughTheFileEachLineEnds) {
  // What the calibration reader reserves from: the file's size, and the
  // bytes through the current line, line ends and skipped lines included.
  TempDir dir;
  const std::string p = dir.Write("a.csv", "a,b\r\n# note\n1,2\n\n30,40\n");
  CsvReader csv(p);
  EXPECT_EQ(csv.file_size(), 23u);
  EXPECT_EQ(csv.bytes_through_line(), 5u);  // "a,b\r\n"
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.bytes_through_line(), 16u);  // + "# note\n1,2\n"
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.bytes_through_line(), 23u);  // + "\n30,40\n"
  EXPECT_FALSE(csv.Next());
}

TEST(CsvReader, UnquotesQuotedFieldsAndKeepsTheRowTextAsWritten) {
  TempDir dir;
  const std::string p = dir.Write("a.csv", "note,x\n\"a, \"\"quoted\"\" note\",7\n");
  CsvReader csv(p);
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.field(0), "a, \"quoted\" note");
  EXPECT_EQ(csv.Number(1), 7.0);
  EXPECT_EQ(csv.row_text(), "\"a, \"\"quoted\"\" note\",7");
}

TEST(CsvReader, FindsColumnsByNameInAnyOrder) {
  TempDir dir;
  CsvReader csv(dir.Write("a.csv", "z, y ,x\n1,2,3\n"));
  EXPECT_EQ(csv.RequireColumn("x"), 2);
  EXPECT_EQ(csv.RequireColumn("y"), 1);  // blanks around names are ignored
  EXPECT_FALSE(csv.FindColumn("w").has_value());
}

TEST(CsvReader, MissingColumnNamesTheHeaderLine) {
  TempDir dir;
  const std::string p = dir.Write("a.csv", "# comment\na,b\n");
  CsvReader csv(p);
  EXPECT_EQ(InputErrorOf([&] { csv.RequireColumn("range_m"); }),
            p + ":2:1: missing column 'range_m' in the header row");
}

TEST(CsvReader, RowWithTheWrongNumberOfFieldsNamesItsLine) {
  TempDir dir;
  const std::string p = dir.Write("a.csv", "a,b\n1,2\n1,2,3\n");
  CsvReader csv(p);
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(InputErrorOf([&] { csv.Next(); }), p + ":3: row has 3 fields but the header has 2");
}

TEST(CsvReader, UnclosedQuoteNamesLineAndColumn) {
  TempDir dir;
  const std::string p = dir.Write("a.csv", "a,b\n1,\"open\n");
  CsvReader csv(p);
  EXPECT_THAT(InputErrorOf([&] { csv.Next(); }), HasSubstr(p + ":2:3: unclosed quote"));
}

TEST(CsvReader, BadNumberNamesLineColumnAndValue) {
  TempDir dir;
  const std::string p = dir.Write("a.csv", "a,b,c\n1,2,x7\n");
  CsvReader csv(p);
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(InputErrorOf([&] { csv.Number(2); }),
            p + ":2:5: column 'c' value 'x7': a number is required");
}

TEST(CsvReader, ColumnsCountCharactersNotBytes) {
  TempDir dir;
  // "é" is two bytes in UTF-8 but one column in an editor.
  const std::string p = dir.Write("a.csv", "name,v\nél,bad\n");
  CsvReader csv(p);
  ASSERT_TRUE(csv.Next());
  EXPECT_THAT(InputErrorOf([&] { csv.Number(1); }), HasSubstr(p + ":2:4: column 'v'"));
}

TEST(CsvReader, EmptyFileAndCommentOnlyFileAreErrors) {
  TempDir dir;
  const std::string empty = dir.Write("empty.csv", "");
  EXPECT_THAT(InputErrorOf([&] { CsvReader c(empty); }), HasSubstr(empty + ":1: empty file"));
  const std::string comments = dir.Write("comments.csv", "# nothing\n\n# here\n");
  EXPECT_THAT(InputErrorOf([&] { CsvReader c(comments); }), HasSubstr("empty file"));
}

TEST(CsvReader, DuplicateColumnNameIsAnError) {
  TempDir dir;
  const std::string p = dir.Write("a.csv", "a,b,a\n");
  EXPECT_EQ(InputErrorOf([&] { CsvReader c(p); }),
            p + ":1:5: column 'a' appears twice in the header");
}

TEST(CsvReader, MissingFileIsAnErrorNamingIt) {
  EXPECT_THAT(InputErrorOf([] { CsvReader c("/nonexistent/m.csv"); }),
              HasSubstr("/nonexistent/m.csv: cannot open for reading"));
}

TEST(CsvReader, LinesLongerThanTheReadBufferAreReadWhole) {
  TempDir dir;
  const std::string long_note(3 << 20, 'n');  // 3 MiB, over the 1 MiB buffer
  const std::string p = dir.Write("a.csv", "note,x\n" + long_note + ",5\n6\x20,7\n");
  CsvReader csv(p);
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.field(0).size(), long_note.size());
  EXPECT_EQ(csv.Number(1), 5.0);
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.line_number(), 3u);
}

TEST(CsvReader, ANulByteIsFoundWhereverItsLineSitsInTheReadBuffer) {
  // The 1 MiB buffer is searched for a NUL once per read and a line only
  // when its buffer holds one: a NUL in the first buffer's lines, in a line
  // that crosses into the next buffer, and in the second buffer's lines.
  TempDir dir;
  const std::string row = "1234567,8\n";  // 10 bytes
  const std::size_t rows = (3 << 20) / row.size();
  // Line k starts at byte 4 + 10 (k - 2), after the header "a,b\n"; this one holds byte 2^20.
  const std::size_t crossing = 2 + ((1 << 20) - 4) / row.size();
  for (const std::size_t bad : {std::size_t{3}, crossing, crossing + 1000}) {
    std::string text = "a,b\n";
    for (std::size_t k = 0; k < rows; ++k) text += row;
    text[4 + (bad - 2) * row.size() + 2] = '\0';  // line `bad`, column 3
    const std::string p = dir.Write("a.csv", text);
    const std::string message = InputErrorOf([&] {
      CsvReader csv(p);
      while (csv.NextRowText()) {
      }
    });
    EXPECT_THAT(message, HasSubstr(p + ":" + std::to_string(bad) + ":3: not a text file (a NUL byte)"))
        << "line " << bad;
  }
}

}  // namespace
}  // namespace eocal::io
