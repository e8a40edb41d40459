#include "eocal/calib/problem.h"

#include <algorithm>
#include <cmath>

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
  if (!problem.row_sigma.empty()) {
    sub.row_sigma.reserve(n);
    for (std::size_t k = 0; k < n; ++k) sub.row_sigma.push_back(problem.row_sigma[set[k]]);
  }
  return sub;
}

geo::SightingNoise NoiseOfRow(const CalibrationProblem& problem, std::size_t i, const geo::SightingNoise& noise) {
  if (problem.row_sigma.empty()) return noise;
  geo::SightingNoise row = noise;
  for (int q = 0; q < geo::kNumNoisy; ++q) {
    if (std::isfinite(problem.row_sigma[i][q])) row.sigma[q] = problem.row_sigma[i][q];
  }
  return row;
}

}  // namespace eocal::calib
