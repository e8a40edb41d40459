#include "eocal/calib/pipeline/tie_targets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Core>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {
namespace {

// The index of the unit vector of `los` farthest in angle from los[from].
std::size_t Farthest(const std::vector<Eigen::Vector3d>& los, std::size_t from, double& cos_angle) {
  std::size_t best = from;
  cos_angle = 1;
  for (std::size_t j = 0; j < los.size(); ++j) {
    const double c = los[from].dot(los[j]);
    if (c < cos_angle) cos_angle = c, best = j;
  }
  return best;
}

// The largest angle between two of the unit vectors `los` (degrees).
double Spread(const std::vector<Eigen::Vector3d>& los) {
  double smallest_cos = 1;
  if (los.size() <= 2048) {
    for (std::size_t a = 0; a < los.size(); ++a) {
      for (std::size_t b = a + 1; b < los.size(); ++b) smallest_cos = std::min(smallest_cos, los[a].dot(los[b]));
    }
  } else {
    // Farthest-point sweeps: each from the last one's far end.
    std::size_t from = 0;
    for (int sweep = 0; sweep < 4; ++sweep) {
      double c;
      from = Farthest(los, from, c);
      smallest_cos = std::min(smallest_cos, c);
    }
  }
  return std::acos(std::clamp(smallest_cos, -1.0, 1.0)) * geo::kDegPerRad;
}

std::string Describe(const char* format, double a, double b = 0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

}  // namespace

std::vector<TiePlacement> PlaceTieTargets(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                                          const geo::SensorVector& seed, const TieTargetOptions& options) {
  std::vector<TiePlacement> placements;
  std::vector<int> placement_of(problem.targets.size(), -1);
  for (std::size_t p = 0; p < problem.targets.size(); ++p) {
    if (!problem.targets[p].is_tie()) continue;
    placement_of[p] = static_cast<int>(placements.size());
    placements.emplace_back().target = static_cast<int>(p);
  }
  if (placements.empty()) return placements;
  // Per tie target: the ECEF sum of its geo-located sightings, then its lines of sight.
  const geo::Geolocator geolocator(seed);
  std::vector<Eigen::Vector3d> sum(placements.size(), Eigen::Vector3d::Zero());
  std::vector<std::vector<std::size_t>> sightings(placements.size());
  // (The ranged sightings: what geo-locates a target by itself.)
  for (const std::size_t i : set) {
    const Observation& o = problem.observations[i];
    const int t = placement_of[o.target];
    if (t < 0 || o.kind != ObservationKind::kRangedSighting) continue;
    sum[t] += geolocator.LocateInEcef(o.sighting);
    sightings[t].push_back(i);
  }
  std::vector<Eigen::Vector3d> los;
  for (std::size_t t = 0; t < placements.size(); ++t) {
    TiePlacement& tie = placements[t];
    tie.sightings = sightings[t].size();
    if (tie.sightings == 0) {
      tie.left_out = "no laser-ranged sighting in the solve set";
      continue;
    }
    const Eigen::Vector3d mean = sum[t] / static_cast<double>(tie.sightings);
    tie.position = geo::GeodeticFromEcef(mean);
    los.clear();
    for (const std::size_t i : sightings[t]) {
      const geo::Sighting& s = problem.observations[i].sighting;
      los.push_back((mean - geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m})).normalized());
    }
    tie.spread_deg = Spread(los);
    if (tie.sightings < options.min_sightings) {
      tie.left_out = "seen in " + std::to_string(tie.sightings) + (tie.sightings == 1 ? " sighting" : " sightings") +
                     " (a tie target needs " + std::to_string(options.min_sightings) +
                     " or more, from lines of sight " + Describe("%.0f deg apart)", options.min_angle_deg);
    } else if (tie.spread_deg < options.min_angle_deg) {
      tie.left_out = "its " + std::to_string(tie.sightings) +
                     Describe(" sightings' lines of sight lie within %.1f deg of each other (a tie target needs two "
                              "%.0f deg apart: sight it from other headings)",
                              tie.spread_deg, options.min_angle_deg);
    }
  }
  return placements;
}

}  // namespace eocal::calib
