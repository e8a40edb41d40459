#include "eocal/io/number.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "eocal/io/text.h"

namespace eocal::io {
namespace {}  // namespace

std::optional<double> ParseFiniteDouble(std::string_view text) {
  text = TrimBlanks(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string_view WhyNotAFiniteNumber(std::string_view text) {
  text = TrimBlanks(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ptr != end || text.empty()) return "a number is required";
  if (ec == std::errc::result_out_of_range) return "beyond the range of a double";
  if (ec != std::errc()) return "a number is required";
  return "not a finite number";
}

void AppendDouble(double x, std::string& out) {
  char buffer[32];  // the longest shortest-form double is 24 characters
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  (void)ec;  // cannot fail with this buffer
  out.append(buffer, ptr);
}

std::string FormatDouble(double x) {
  std::string s;
  AppendDouble(x, s);
  return s;
}

}  // namespace eocal::io
