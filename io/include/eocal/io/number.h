// Numbers in files: read with std::from_chars, written with std::to_chars in
// the shortest form that reads back to the same double.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace eocal::io {

/// Parses a whole field as a finite double. Surrounding blanks and one
/// leading '+' are accepted; anything else (empty text, trailing characters,
/// "nan", "inf", a value that overflows) gives nullopt.
std::optional<double> ParseFiniteDouble(std::string_view text);

/// Why ParseFiniteDouble refuses `text`: "a number is required" (empty, or
/// text that is not a number), "not a finite number" (nan, inf) or "beyond
/// the range of a double" (1e400).
std::string_view WhyNotAFiniteNumber(std::string_view text);

/// The shortest decimal text that std::from_chars reads back as exactly `x`.
std::string FormatDouble(double x);

/// Appends FormatDouble(x) to `out` without a temporary string.
void AppendDouble(double x, std::string& out);

}  // namespace eocal::io
