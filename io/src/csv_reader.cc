#include "eocal/io/csv_reader.h"

#include <cerrno>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>

#include "eocal/geo/input_error.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {
namespace {

constexpr std::size_t kBufferBytes = 1 << 20;

bool IsCommentOrBlank(std::string_view line) {
  const std::string_view t = TrimBlanks(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)), row_(path_, columns_) {
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) throw InputError(path_ + ": is a folder, not a file");
  file_ = std::fopen(path_.c_str(), "rb");
  if (file_ == nullptr) {
    throw InputError(path_ + ": cannot open for reading: " + std::strerror(errno));
  }
  buffer_ = std::make_unique<char[]>(kBufferBytes);
  if (std::filesystem::is_regular_file(path_, ec)) {
    const auto size = std::filesystem::file_size(path_, ec);
    if (!ec) file_size_ = static_cast<std::size_t>(size);
  }
  bool found_header = false;
  while (ReadLine()) {
    if (line_number_ == 1 && line_.starts_with("\xEF\xBB\xBF")) line_.remove_prefix(3);
    if (IsCommentOrBlank(line_)) continue;
    found_header = true;
    break;
  }
  if (!found_header) {
    throw InputError(path_ + ":" + std::to_string(line_number_ == 0 ? 1 : line_number_) +
                     ": empty file: expected a header row naming the columns");
  }
  header_text_ = std::string(line_);
  header_line_number_ = line_number_;
  row_.Assign(line_, line_number_, /*any_field_count=*/true);
  for (std::size_t i = 0; i < row_.size(); ++i) {
    std::string name(TrimBlanks(row_.field(static_cast<int>(i))));
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      if (columns_[j] == name) {
        throw InputError(path_ + ":" + std::to_string(line_number_) + ":" +
                         std::to_string(row_.TextColumnOf(static_cast<int>(i))) + ": column " +
                         QuotedForMessage(name) + " appears twice in the header");
      }
    }
    columns_.push_back(std::move(name));
  }
}

CsvReader::~CsvReader() {
  if (file_ != nullptr) std::fclose(file_);
}

std::optional<int> CsvReader::FindColumn(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

int CsvReader::RequireColumn(std::string_view name) const {
  if (const auto i = FindColumn(name)) return *i;
  throw InputError(path_ + ":" + std::to_string(header_line_number_) + ":1: missing column '" +
                   std::string(name) + "' in the header row");
}

std::vector<int> CsvReader::RequireColumns(const std::vector<std::string_view>& names) const {
  std::vector<int> index;
  std::string missing, hint;
  int absent = 0;
  for (const std::string_view name : names) {
    if (const auto i = FindColumn(name)) {
      index.push_back(*i);
      continue;
    }
    index.push_back(-1);
    missing += (absent++ > 0 ? ", '" : "'") + std::string(name) + "'";
    for (const std::string& column : columns_) {
      const bool same = column.size() == name.size() &&
                        std::equal(column.begin(), column.end(), name.begin(), [](char a, char b) {
                          return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
                        });
      if (same && hint.empty()) hint = " (column names are lower case: the header has '" + column + "')";
    }
  }
  if (absent == 0) return index;
  if (columns_.size() == 1 && columns_[0].find(';') != std::string::npos) {
    hint = " (the header row is one column holding ';': eocal reads comma-separated columns)";
  }
  throw InputError(path_ + ":" + std::to_string(header_line_number_) + ":1: missing column" +
                   (absent > 1 ? "s " : " ") + missing + " in the header row" + hint);
}

bool CsvReader::ReadLine() {
  // Fast path: the whole line is in the buffer; line_ views it in place.
  if (buffer_begin_ < buffer_end_) {
    const char* begin = buffer_.get() + buffer_begin_;
    const std::size_t available = buffer_end_ - buffer_begin_;
    if (const void* newline = std::memchr(begin, '\n', available)) {
      const std::size_t n = static_cast<const char*>(newline) - begin;
      buffer_begin_ += n + 1;
      return FinishLine(std::string_view(begin, n), buffer_has_nul_);
    }
  }
  // Slow path: the line crosses the end of the buffer (or the file ends
  // without a line end). Gather it in spill_.
  spill_.clear();
  bool got_any = false;
  for (;;) {
    if (buffer_begin_ == buffer_end_) {
      if (at_eof_) break;
      buffer_begin_ = 0;
      buffer_end_ = std::fread(buffer_.get(), 1, kBufferBytes, file_);
      buffer_has_nul_ = std::memchr(buffer_.get(), '\0', buffer_end_) != nullptr;
      if (buffer_end_ == 0) {
        if (std::ferror(file_)) {
          throw InputError(path_ + ":" + std::to_string(line_number_ + 1) +
                           ": read error: " + std::strerror(errno));
        }
        at_eof_ = true;
        break;
      }
    }
    const char* begin = buffer_.get() + buffer_begin_;
    const std::size_t available = buffer_end_ - buffer_begin_;
    const void* newline = std::memchr(begin, '\n', available);
    got_any = true;
    if (newline != nullptr) {
      const std::size_t n = static_cast<const char*>(newline) - begin;
      spill_.append(begin, n);
      buffer_begin_ += n + 1;
      break;
    }
    spill_.append(begin, available);
    buffer_begin_ = buffer_end_;
  }
  if (!got_any) return false;
  return FinishLine(spill_);
}

bool CsvReader::FinishLine(std::string_view line, bool may_hold_nul) {
  bytes_through_line_ += line.size() + 1;  // and its line end
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  line_ = line;
  ++line_number_;
  if (const std::size_t nul = may_hold_nul ? line_.find('\0') : std::string_view::npos;
      nul != std::string_view::npos) {
    throw InputError(path_ + ":" + std::to_string(line_number_) + ":" +
                     std::to_string(TextColumn(line_, nul)) +
                     ": not a text file (a NUL byte); expected UTF-8 CSV");
  }
  return true;
}

bool CsvReader::NextRowText() {
  while (ReadLine()) {
    if (!IsCommentOrBlank(line_)) return true;
  }
  return false;
}

bool CsvReader::Next() {
  if (!NextRowText()) return false;
  row_.Assign(line_, line_number_);
  return true;
}

}  // namespace eocal::io
