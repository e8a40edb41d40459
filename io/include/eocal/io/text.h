// Small text helpers shared by the readers.
#pragma once

#include <string>
#include <string_view>

namespace eocal::io {

/// `s` without leading and trailing spaces and tabs.
constexpr std::string_view TrimBlanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// `value` in single quotes for an error message, safe on a terminal:
/// printable UTF-8 as it is; control characters (C0, DEL, C1) and bytes
/// that are not UTF-8 as \xNN; longer than `max_chars` characters, cut
/// there (never inside a character) with "...".
std::string QuotedForMessage(std::string_view value, std::size_t max_chars = 40);

/// Appends `field` to a CSV row, quoted (with doubled quotes) only when it
/// holds a comma, a quote, a line end or leading or trailing blanks.
void AppendCsvField(std::string_view field, std::string& row);

}  // namespace eocal::io
