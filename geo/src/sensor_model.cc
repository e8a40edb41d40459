#include "eocal/geo/sensor_model.h"

#include <charconv>

namespace eocal::geo {

std::string WhyMotionIsNeeded(const TermSet& free, const SensorVector& values, std::string_view owner) {
  for (const TermInfo& row : kTerms) {
    if (!NeedsMotion(row.term)) continue;
    const std::string key(row.key);
    if (free[IndexOf(row.term)]) return key + " is estimated";
    const double value = At(values, row.term);
    if (value == 0) continue;
    char text[32];
    char* end = std::to_chars(text, text + sizeof text, value / row.internal_per_file_unit).ptr;
    const std::string amount = std::string(text, static_cast<std::size_t>(end - text)) + " " + std::string(row.unit);
    if (owner.empty()) return key + " is held at " + amount;
    return std::string(owner) + " " + key + " is " + amount;
  }
  return "";
}

}  // namespace eocal::geo
