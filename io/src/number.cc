#include "eocal/io/number.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "eocal/io/text.h"

namespace eocal::io {
namespace {

// A field read by std::from_chars: surrounding blanks and one leading '+'
// allowed; `whole` when the number is the whole field.
struct FieldNumber {
  double value = 0;
  std::errc error = std::errc::invalid_argument;
  bool whole = false;
};

FieldNumber ReadFieldNumber(std::string_view text) {
  text = TrimBlanks(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  FieldNumber f;
  if (text.empty()) return f;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, f.value);
  f.error = ec;
  f.whole = ptr == end;
  return f;
}

}  // namespace

std::optional<double> detail::ParseFiniteDoubleTrimming(std::string_view text) {
  const FieldNumber f = ReadFieldNumber(text);
  if (!f.whole || f.error != std::errc() || !std::isfinite(f.value)) return std::nullopt;
  return f.value;
}

std::string_view WhyNotAFiniteNumber(std::string_view text) {
  const FieldNumber f = ReadFieldNumber(text);
  if (!f.whole) return "a number is required";
  if (f.error == std::errc::result_out_of_range) return "beyond the range of a double";
  if (f.error != std::errc()) return "a number is required";
  return "not a finite number";
}

void AppendDouble(double x, std::string& out) {
  char buffer[kMaxDoubleChars];
  out.append(buffer, WriteDouble(x, buffer));
}

std::string FormatDouble(double x) {
  std::string s;
  AppendDouble(x, s);
  return s;
}

}  // namespace eocal::io
