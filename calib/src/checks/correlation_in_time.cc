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

double LikelyOptimism(double lag1, double lag2, double per_pass) {
  if (lag1 <= 0) return 1;
  // rho(L) = f a^L: a part f of each residual's variance decays by a per
  // sighting (lag2 / lag1), the rest is independent.
  const double a = std::clamp(lag2 / lag1, 0.0, 0.9999);
  const double f = a > 0 ? std::min(1.0, lag1 / a) : lag1;
  const int n = std::max(1, static_cast<int>(std::lround(per_pass)));
  // A pass's mean: its variance over the independent one's.
  double sum = 0, power = 1;
  for (int lag = 1; lag < n; ++lag) {
    power *= a;
    sum += (1.0 - static_cast<double>(lag) / n) * power;
  }
  return std::sqrt(1 + 2 * f * sum);
}

CorrelationInTime CheckCorrelationInTime(const CalibrationProblem& problem,
                                         const std::vector<Eigen::Vector3d>& decorrelated,
                                         const std::vector<bool>& kept) {
  CorrelationInTime out;
  double products = 0, squares = 0, product_squares = 0, products2 = 0, squares2 = 0;
  std::size_t in_passes = 0;
  for (const auto& [route, members] : ByRouteInTime(problem, kept)) {
    if (members.empty()) continue;
    const double gap_limit = 10 * MedianGap(problem, members);
    ++out.passes;
    ++in_passes;
    for (std::size_t k = 1; k < members.size(); ++k) {
      const std::size_t i = members[k - 1], j = members[k];
      if (problem.observations[j].time_s - problem.observations[i].time_s > gap_limit) {
        ++out.passes;
        ++in_passes;
        continue;
      }
      ++in_passes;
      const Eigen::Vector3d p = decorrelated[i].cwiseProduct(decorrelated[j]);
      products += p.sum();
      product_squares += p.squaredNorm();
      squares += 0.5 * (decorrelated[i].squaredNorm() + decorrelated[j].squaredNorm());
      ++out.pairs;
      // Two apart, within the same pass: how fast the correlation decays.
      if (k >= 2 && problem.observations[i].time_s - problem.observations[members[k - 2]].time_s <= gap_limit) {
        const std::size_t h = members[k - 2];
        products2 += decorrelated[h].dot(decorrelated[j]);
        squares2 += 0.5 * (decorrelated[h].squaredNorm() + decorrelated[j].squaredNorm());
      }
    }
  }
  if (out.pairs == 0 || squares <= 0 || product_squares <= 0) return out;
  out.lag1 = products / squares;
  out.z = products / std::sqrt(product_squares);
  out.significant = out.z > kCorrelationInTimeZ;
  out.optimism = LikelyOptimism(out.lag1, squares2 > 0 ? products2 / squares2 : 0.0,
                                static_cast<double>(in_passes) / static_cast<double>(out.passes));
  return out;
}

}  // namespace eocal::calib
