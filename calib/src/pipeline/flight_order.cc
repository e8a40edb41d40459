#include "eocal/calib/pipeline/flight_order.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

namespace eocal::calib {

std::vector<std::size_t> InFlightOrder(const CalibrationProblem& problem, std::vector<std::size_t> set) {
  // Each route's first line in the file: where the route comes.
  std::map<std::string, std::size_t> first_line;
  for (const std::size_t i : set) {
    const Observation& o = problem.observations[i];
    auto [it, inserted] = first_line.try_emplace(o.route, o.line);
    if (!inserted) it->second = std::min(it->second, o.line);
  }
  // Ranked by that line, then by name (observations built without lines).
  std::vector<std::pair<std::size_t, std::string>> routes;
  for (const auto& [route, line] : first_line) routes.emplace_back(line, route);
  std::sort(routes.begin(), routes.end());
  std::map<std::string, std::size_t> rank;
  for (std::size_t r = 0; r < routes.size(); ++r) rank[routes[r].second] = r;
  std::vector<std::size_t> route_rank(set.size());
  for (std::size_t k = 0; k < set.size(); ++k) route_rank[k] = rank[problem.observations[set[k]].route];
  std::vector<std::size_t> order(set.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Observation &x = problem.observations[set[a]], &y = problem.observations[set[b]];
    if (route_rank[a] != route_rank[b]) return route_rank[a] < route_rank[b];
    if (x.time_s != y.time_s) return x.time_s < y.time_s;
    if (x.line != y.line) return x.line < y.line;
    return a < b;
  });
  std::vector<std::size_t> out(set.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = set[order[k]];
  return out;
}

}  // namespace eocal::calib
