// The order in which a flight made its sightings, for what depends on it
// (the report's convergence as sightings are added). A measurements file
// may come in any order: sorted by target or by route, or two sorties
// joined whose clocks both start at 0. So time orders the sightings only
// within a route; the routes come in the order the file first names them.
#pragma once

#include <cstddef>
#include <vector>

#include "eocal/calib/problem.h"

namespace eocal::calib {

/// The observations `set` indexes in `problem`, reordered: by route (in the
/// order of each route's first line in the file), then time_s, then line.
std::vector<std::size_t> InFlightOrder(const CalibrationProblem& problem, std::vector<std::size_t> set);

}  // namespace eocal::calib
