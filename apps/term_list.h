// Terms named on the command line (--estimate KEY,KEY,...).
#pragma once

#include <string>
#include <vector>

#include "eocal/geo/sensor_model.h"

namespace eocal::apps {

/// The terms whose keys are `keys` (docs/geometry.md, the terms). Throws
/// InputError naming `option` and the key for one that is not a term, or
/// that is given twice, listing the known keys.
std::vector<geo::Term> ParseTermList(const std::vector<std::string>& keys, const std::string& option);

/// Every key of the catalogue, comma-separated, for help texts and messages.
std::string AllTermKeys();

}  // namespace eocal::apps
