// Numbers in files: read with std::from_chars, written with std::to_chars in
// the shortest form that reads back to the same double.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace eocal::io {

namespace detail {
/// TryParseFiniteDouble's general path, for any field: trims blanks and a '+'.
std::optional<double> ParseFiniteDoubleTrimming(std::string_view text);
}  // namespace detail

/// Parses a whole field as a finite double into `x`; false (and `x`
/// unspecified) if it is not one. Surrounding blanks and one leading '+'
/// are accepted; anything else (empty text, trailing characters, "nan",
/// "inf", a value that overflows) is refused.
///
/// Inline: it is the hot path of every reader (10^7 numbers in a 10^6-row
/// geolocate). A number alone is parsed in place; anything else, and any
/// failure, takes the trimming path, which decides.
inline bool TryParseFiniteDouble(std::string_view text, double& x) {
  if (!text.empty() && text.front() != ' ' && text.front() != '\t' && text.front() != '+' &&
      text.back() != ' ' && text.back() != '\t') {
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (error == std::errc() && end == text.data() + text.size() && std::isfinite(x)) return true;
  }
  const std::optional<double> value = detail::ParseFiniteDoubleTrimming(text);
  if (value) x = *value;
  return value.has_value();
}

/// TryParseFiniteDouble's value, or nullopt.
inline std::optional<double> ParseFiniteDouble(std::string_view text) {
  double x;
  if (TryParseFiniteDouble(text, x)) return x;
  return std::nullopt;
}

/// Why ParseFiniteDouble refuses `text`: "a number is required" (empty, or
/// text that is not a number), "not a finite number" (nan, inf) or "beyond
/// the range of a double" (1e400).
std::string_view WhyNotAFiniteNumber(std::string_view text);

/// The shortest decimal text that std::from_chars reads back as exactly `x`.
std::string FormatDouble(double x);

/// Appends FormatDouble(x) to `out` without a temporary string.
void AppendDouble(double x, std::string& out);

/// The longest text FormatDouble gives ("-2.2250738585072014e-308").
constexpr std::size_t kMaxDoubleChars = 24;

/// Writes FormatDouble(x) at `out`, which has room for kMaxDoubleChars;
/// returns the end of what it wrote. For a writer that puts several
/// numbers in one buffer and appends them at once.
inline char* WriteDouble(double x, char* out) {
  return std::to_chars(out, out + kMaxDoubleChars, x).ptr;
}

}  // namespace eocal::io
