#include "eocal/io/text.h"

namespace eocal::io {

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
