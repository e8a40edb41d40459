#include "eocal/calib/problem.h"

#include <algorithm>

namespace eocal::calib {

CalibrationProblem Subset(const CalibrationProblem& problem, const std::vector<std::size_t>& set, std::size_t first) {
  CalibrationProblem sub;
  sub.targets = problem.targets;
  sub.has_motion = problem.has_motion;
  const std::size_t n = std::min(first, set.size());
  sub.observations.reserve(n);
  for (std::size_t k = 0; k < n; ++k) sub.observations.push_back(problem.observations[set[k]]);
  if (!problem.images.empty()) {
    sub.images.reserve(n);
    for (std::size_t k = 0; k < n; ++k) sub.images.push_back(problem.images[set[k]]);
  }
  return sub;
}

}  // namespace eocal::calib
