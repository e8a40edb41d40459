#include "eocal/io/csv_row.h"

#include <cstring>

#include "eocal/geo/input_error.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {

std::size_t TextColumn(std::string_view line, std::size_t byte_offset) {
  std::size_t column = 1;
  for (std::size_t i = 0; i < byte_offset && i < line.size(); ++i) {
    if ((static_cast<unsigned char>(line[i]) & 0xC0) != 0x80) ++column;
  }
  return column;
}

void CsvRow::Assign(std::string_view line, std::size_t line_number, bool any_field_count) {
  line_ = line;
  line_number_ = line_number;
  fields_.clear();
  field_starts_.clear();
  unquoted_.clear();
  const char* const data = line.data();
  const std::size_t n = line.size();
  std::size_t i = 0;
  for (;;) {
    field_starts_.push_back(i);
    std::size_t j = i;
    while (j < n && (data[j] == ' ' || data[j] == '\t')) ++j;
    if (j < n && data[j] == '"') {
      // Quoted fields are unescaped into unquoted_, reserved for the whole
      // line at its first quote so that views into it stay valid.
      if (unquoted_.empty()) unquoted_.reserve(n);
      const std::size_t begin = unquoted_.size();
      std::size_t k = j + 1;
      bool closed = false;
      while (k < n) {
        if (data[k] == '"') {
          if (k + 1 < n && data[k + 1] == '"') {
            unquoted_.push_back('"');
            k += 2;
            continue;
          }
          closed = true;
          ++k;
          break;
        }
        unquoted_.push_back(data[k++]);
      }
      if (!closed) {
        throw InputError(*path_ + ":" + std::to_string(line_number_) + ":" + std::to_string(TextColumn(line, j)) +
                         ": unclosed quote (a quoted field may not span lines)");
      }
      while (k < n && (data[k] == ' ' || data[k] == '\t')) ++k;
      if (k < n && data[k] != ',') {
        throw InputError(*path_ + ":" + std::to_string(line_number_) + ":" + std::to_string(TextColumn(line, k)) +
                         ": text after the closing quote of a field");
      }
      fields_.emplace_back(unquoted_.data() + begin, unquoted_.size() - begin);
      if (k >= n) break;
      i = k + 1;
    } else {
      // memchr on pointers: no bounds checks (substr's) in the loop that
      // splits every row of a file.
      const char* const comma = static_cast<const char*>(std::memchr(data + j, ',', n - j));
      if (comma == nullptr) {
        fields_.emplace_back(data + i, n - i);
        break;
      }
      fields_.emplace_back(data + i, static_cast<std::size_t>(comma - data) - i);
      i = static_cast<std::size_t>(comma - data) + 1;
    }
  }
  if (!any_field_count && fields_.size() != columns_->size()) {
    FailLine("row has " + std::to_string(fields_.size()) + " fields but the header has " +
             std::to_string(columns_->size()));
  }
}

void CsvRow::FailNumber(int column) const { Fail(column, WhyNotAFiniteNumber(fields_[column])); }

std::optional<double> CsvRow::OptionalNumber(int column) const {
  if (TrimBlanks(fields_[column]).empty()) return std::nullopt;
  return Number(column);
}

std::size_t CsvRow::TextColumnOf(int column) const { return TextColumn(line_, field_starts_[column]); }

void CsvRow::Fail(int column, std::string_view problem) const {
  throw InputError(*path_ + ":" + std::to_string(line_number_) + ":" +
                   std::to_string(TextColumn(line_, field_starts_[column])) + ": column '" + (*columns_)[column] +
                   "' value " + QuotedForMessage(fields_[column]) + ": " + std::string(problem));
}

void CsvRow::FailLine(std::string_view problem) const {
  throw InputError(*path_ + ":" + std::to_string(line_number_) + ": " + std::string(problem));
}

}  // namespace eocal::io
