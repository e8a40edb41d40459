// One data row of a CSV file, split into its fields, with what a message
// about any of them needs: the file's path, its column names and the line.
//
// CsvReader keeps one for its current row. A caller that parses rows on
// several threads (io::GeolocateFile) gives each thread its own and hands
// it rows' text: the row keeps only views of the header it was made with,
// so the reader must outlive it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eocal/io/number.h"

namespace eocal::io {

class CsvRow {
 public:
  /// A row of the file `path` whose header names `columns`; both must
  /// outlive the row.
  CsvRow(const std::string& path, const std::vector<std::string>& columns) : path_(&path), columns_(&columns) {}

  /// Splits `line` (without its line end), the file's line `line_number`
  /// (from 1). The line's text must stay in place while the row is used.
  /// Throws InputError for broken quoting and, unless `any_field_count`, for
  /// a field count that differs from the header's.
  void Assign(std::string_view line, std::size_t line_number, bool any_field_count = false);

  /// The row as written, without its line end.
  std::string_view text() const { return line_; }
  /// 1-based line number of the row in its file.
  std::size_t line_number() const { return line_number_; }
  std::size_t size() const { return fields_.size(); }
  /// Field `column` (unquoted, blanks kept).
  std::string_view field(int column) const { return fields_[column]; }
  /// Field `column` as a finite double. Throws InputError when it is empty,
  /// is not a number, or is NaN or infinite. Inline: every number of every
  /// row goes through it.
  double Number(int column) const {
    double x;
    if (!TryParseFiniteDouble(fields_[column], x)) FailNumber(column);
    return x;
  }
  /// As Number(), but an empty field gives nullopt.
  std::optional<double> OptionalNumber(int column) const;
  /// The column (from 1, as a text editor counts) where field `column` starts.
  std::size_t TextColumnOf(int column) const;
  /// Throws InputError "path:line:col: column 'name' value 'v': problem" for
  /// field `column`.
  [[noreturn]] void Fail(int column, std::string_view problem) const;
  /// Throws InputError "path:line: problem".
  [[noreturn]] void FailLine(std::string_view problem) const;

 private:
  /// Fail(column, why field `column` is not a finite number).
  [[noreturn]] void FailNumber(int column) const;

  const std::string* path_;
  const std::vector<std::string>* columns_;
  std::string_view line_;
  std::size_t line_number_ = 0;
  std::vector<std::string_view> fields_;
  std::vector<std::size_t> field_starts_;  // byte offset of each field in line_
  std::string unquoted_;                   // storage for quoted fields
};

/// The column (from 1, as a text editor counts: characters, not bytes) of
/// byte `byte_offset` of `line`.
std::size_t TextColumn(std::string_view line, std::size_t byte_offset);

}  // namespace eocal::io
