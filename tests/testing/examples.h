// The repository's bundled examples, for the tests that run on them.
#pragma once

#include <string>
#include <string_view>

namespace eocal::testing {

/// `relative` under examples/ in the source tree ("modern_flight.yaml",
/// "flight/measurements.csv").
inline std::string ExamplePath(std::string_view relative) {
  return std::string(EOCAL_SOURCE_DIR) + "/examples/" + std::string(relative);
}

}  // namespace eocal::testing
