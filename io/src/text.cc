#include "eocal/io/text.h"

namespace eocal::io {
namespace {

// The length of the UTF-8 sequence at the start of `s` (1-4), or 0 when it
// is not one: a stray continuation byte, a truncated sequence, an overlong
// form, a surrogate or a code point past U+10FFFF. `code` gets its value.
std::size_t Utf8SequenceAt(std::string_view s, char32_t& code) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(0);
  if (b0 < 0x80) {
    code = b0;
    return 1;
  }
  std::size_t n;
  if ((b0 & 0xe0) == 0xc0) {
    n = 2, code = b0 & 0x1f;
  } else if ((b0 & 0xf0) == 0xe0) {
    n = 3, code = b0 & 0x0f;
  } else if ((b0 & 0xf8) == 0xf0) {
    n = 4, code = b0 & 0x07;
  } else {
    return 0;
  }
  if (s.size() < n) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(k) & 0xc0) != 0x80) return 0;
    code = (code << 6) | (byte(k) & 0x3f);
  }
  constexpr char32_t kSmallest[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kSmallest[n] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  return n;
}

}  // namespace

std::string QuotedForMessage(std::string_view value, std::size_t max_chars) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  std::size_t chars = 0, k = 0;
  while (k < value.size() && chars < max_chars) {
    char32_t code = 0;
    const std::size_t n = Utf8SequenceAt(value.substr(k), code);
    const bool control = code < 0x20 || code == 0x7f || (code >= 0x80 && code <= 0x9f);
    if (n == 0 || control) {
      const unsigned char b = static_cast<unsigned char>(value[k]);
      out.append("\\x").push_back(kHex[b >> 4]);
      out.push_back(kHex[b & 0xf]);
      ++k;
    } else {
      out.append(value.substr(k, n));
      k += n;
    }
    ++chars;
  }
  if (k < value.size()) out.append("...");
  out.push_back('\'');
  return out;
}

void AppendCsvField(std::string_view field, std::string& row) {
  const bool needs_quotes = field.find_first_of(",\"\r\n") != std::string_view::npos ||
                            TrimBlanks(field).size() != field.size() ||
                            (!field.empty() && field.front() == '#');
  if (!needs_quotes) {
    row.append(field);
    return;
  }
  row.push_back('"');
  for (const char c : field) {
    if (c == '"') row.push_back('"');
    row.push_back(c);
  }
  row.push_back('"');
}

}  // namespace eocal::io
