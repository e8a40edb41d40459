#include "eocal/calib/checks/correlation_in_time.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace eocal::calib {

namespace {

// Each route's kept observations in time order.
std::map<std::string, std::vector<std::size_t>> ByRouteInTime(const CalibrationProblem& problem,
                                                              const std::vector<bool>& kept) {
  std::map<std::string, std::vector<std::size_t>> routes;
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    if (kept[i]) routes[problem.observations[i].route].push_back(i);
  }
  for (auto& [route, members] : routes) {
    std::stable_sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return problem.observations[a].time_s < problem.observations[b].time_s;
    });
  }
  return routes;
}

double MedianGap(const CalibrationProblem& problem, const std::vector<std::size_t>& members) {
  std::vector<double> gaps;
  for (std::size_t k = 1; k < members.size(); ++k) {
    gaps.push_back(problem.observations[members[k]].time_s - problem.observations[members[k - 1]].time_s);
  }
  if (gaps.empty()) return 0;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return gaps[gaps.size() / 2];
}

}  // namespace

CorrelationInTime CheckCorrelationInTime(const CalibrationProblem& problem,
                                         const std::vector<Eigen::Vector3d>& decorrelated,
                                         const std::vector<bool>& kept) {
  CorrelationInTime out;
  double products = 0, squares = 0, product_squares = 0;
  for (const auto& [route, members] : ByRouteInTime(problem, kept)) {
    if (members.empty()) continue;
    const double gap_limit = 10 * MedianGap(problem, members);
    ++out.passes;
    for (std::size_t k = 1; k < members.size(); ++k) {
      const std::size_t i = members[k - 1], j = members[k];
      if (problem.observations[j].time_s - problem.observations[i].time_s > gap_limit) {
        ++out.passes;
        continue;
      }
      const Eigen::Vector3d p = decorrelated[i].cwiseProduct(decorrelated[j]);
      products += p.sum();
      product_squares += p.squaredNorm();
      squares += 0.5 * (decorrelated[i].squaredNorm() + decorrelated[j].squaredNorm());
      ++out.pairs;
    }
  }
  if (out.pairs == 0 || squares <= 0 || product_squares <= 0) return out;
  out.lag1 = products / squares;
  out.z = products / std::sqrt(product_squares);
  out.significant = out.z > kCorrelationInTimeZ;
  const double rho = std::clamp(out.lag1, 0.0, 0.999);
  out.optimism = std::sqrt((1 + rho) / (1 - rho));
  return out;
}

}  // namespace eocal::calib
