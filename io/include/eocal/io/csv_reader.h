// A streaming CSV reader that knows the file, line and column of every value.
//
// The format of docs/formats.md: UTF-8, comma-separated, one header
// row, lines starting with '#' are comments, blank lines are ignored, column
// order is free. A field may be quoted ("a, b" and "say ""hi""") but may not
// span lines. A UTF-8 byte-order mark and CRLF line ends are accepted. Memory
// is one line and a fixed read buffer, whatever the file's size.
#pragma once

#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eocal/io/csv_row.h"

namespace eocal::io {

class CsvReader {
 public:
  /// Opens `path` read-only and reads its header row. Throws InputError when
  /// the file cannot be opened, holds no header row, or names a column twice.
  explicit CsvReader(std::string path);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::string& path() const { return path_; }
  /// The column names, in file order.
  const std::vector<std::string>& columns() const { return columns_; }
  /// The header line as written (without its line end).
  const std::string& header_text() const { return header_text_; }
  /// The header's line number, from 1.
  std::size_t header_line_number() const { return header_line_number_; }

  /// Index of column `name`, if the header has it.
  std::optional<int> FindColumn(std::string_view name) const;
  /// Index of column `name`; throws InputError naming the header line if absent.
  int RequireColumn(std::string_view name) const;
  /// The index of each of `names`; throws one InputError naming every one
  /// absent, with a hint when the header looks like another convention (a
  /// ';' separator, the names in another case).
  std::vector<int> RequireColumns(const std::vector<std::string_view>& names) const;

  /// Moves to the next data row, skipping comments and blank lines. Returns
  /// false at the end of the file. Throws InputError for a row whose field
  /// count differs from the header's or whose quoting is broken.
  bool Next();
  /// As Next() but without splitting the row: only row_text() and
  /// line_number() describe it (row() still holds the row before). For a
  /// caller that splits rows elsewhere, in a CsvRow of its own
  /// (io::GeolocateFile splits on two threads).
  bool NextRowText();
  /// 1-based line number of the current row (or of the header before Next()).
  std::size_t line_number() const { return line_number_; }
  /// Bytes of the file read through the current line, and the file's size
  /// when opened (0 when it has none, a pipe say): with the rows so far, an
  /// estimate of how many there are, to reserve for them.
  std::size_t bytes_through_line() const { return bytes_through_line_; }
  std::size_t file_size() const { return file_size_; }
  /// The current row as written, without its line end.
  std::string_view row_text() const { return line_; }
  /// The current row, split (after Next()).
  const CsvRow& row() const { return row_; }
  /// Field `column` of the current row (unquoted, blanks kept).
  std::string_view field(int column) const { return row_.field(column); }
  /// The current row's field `column` as a finite double. Throws InputError
  /// when it is empty, is not a number, or is NaN or infinite.
  double Number(int column) const { return row_.Number(column); }
  /// As Number(), but an empty field gives nullopt.
  std::optional<double> OptionalNumber(int column) const { return row_.OptionalNumber(column); }
  /// The column (from 1, as a text editor counts) where field `column` of the
  /// current row starts.
  std::size_t TextColumnOf(int column) const { return row_.TextColumnOf(column); }
  /// Throws InputError "path:line:col: column 'name' value 'v': problem" for
  /// field `column` of the current row.
  [[noreturn]] void Fail(int column, std::string_view problem) const { row_.Fail(column, problem); }
  /// Throws InputError "path:line: problem" for the current line.
  [[noreturn]] void FailLine(std::string_view problem) const { row_.FailLine(problem); }

 private:
  bool ReadLine();  // next physical line into line_; false at end of file
  bool FinishLine(std::string_view line, bool may_hold_nul = true);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;
  std::size_t buffer_begin_ = 0, buffer_end_ = 0;
  bool at_eof_ = false;
  // Whether the buffer's bytes hold a NUL: checked once per read, so that
  // a line in the buffer is searched for one only when it may hold it.
  bool buffer_has_nul_ = false;

  std::string_view line_;  // into buffer_ or spill_; valid until the next ReadLine
  std::string spill_;      // a line that crosses the end of buffer_
  std::size_t line_number_ = 0;
  std::size_t bytes_through_line_ = 0, file_size_ = 0;
  std::string header_text_;
  std::size_t header_line_number_ = 0;
  std::vector<std::string> columns_;
  CsvRow row_;  // views path_ and columns_: declared after them
};

}  // namespace eocal::io
