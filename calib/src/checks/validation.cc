#include "eocal/calib/checks/validation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/units.h"
#include "parallel.h"

namespace eocal::calib {

ValidationStatistics Validate(const CalibrationProblem& problem,
                              const std::vector<std::size_t>& set,
                              const geo::SensorVector& terms, int threads) {
  // The ranged sightings: what geo-locates a target by itself.
  std::vector<std::size_t> ranged;
  const bool all_ranged = std::all_of(set.begin(), set.end(), [&](std::size_t i) {
    return problem.observations[i].kind == ObservationKind::kRangedSighting;
  });
  if (!all_ranged) {
    for (const std::size_t i : set) {
      if (problem.observations[i].kind == ObservationKind::kRangedSighting) ranged.push_back(i);
    }
  }
  const std::vector<std::size_t>& observations = all_ranged ? set : ranged;
  const geo::Geolocator geolocator(terms);
  std::vector<geo::EnuFrame> frames;
  for (const Target& p : problem.targets) frames.emplace_back(p.position);

  ValidationStatistics stats;
  stats.n = observations.size();
  if (stats.n == 0) return stats;
  struct Sums {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
    Eigen::Vector3d enu_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d enu_sum_sq = Eigen::Vector3d::Zero();
  };
  std::vector<Sums> partial(internal::NumChunks(observations.size()));
  internal::ForEachChunk(observations.size(), threads, [&](std::size_t begin, std::size_t end, std::size_t c) {
    Sums& s = partial[c];
    for (std::size_t k = begin; k < end; ++k) {
      const Observation& o = problem.observations[observations[k]];
      const Target& p = problem.targets[o.target];
      const Eigen::Vector3d target_in_ecef = geolocator.LocateInEcef(o.sighting);
      const geo::Geodetic target = geo::GeodeticFromEcef(target_in_ecef);
      const Eigen::Vector3d d(
          std::remainder(target.lon_rad - p.position.lon_rad, 2 * std::numbers::pi) * geo::kDegPerRad,
          (target.lat_rad - p.position.lat_rad) * geo::kDegPerRad, target.height_m - p.position.height_m);
      s.sum += d;
      s.sum_sq += d.cwiseAbs2();
      const Eigen::Vector3d enu = frames[o.target].EnuFromEcef(target_in_ecef);
      s.enu_sum += enu;
      s.enu_sum_sq += enu.cwiseAbs2();
    }
  });
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d enu_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d enu_sum_sq = Eigen::Vector3d::Zero();
  for (const Sums& s : partial) {  // in chunk order: the same for any thread count
    sum += s.sum, sum_sq += s.sum_sq, enu_sum += s.enu_sum, enu_sum_sq += s.enu_sum_sq;
  }
  const double n = static_cast<double>(stats.n);
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d sigma = (sum_sq / n - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  stats.mean = {mean[0], mean[1], mean[2]};
  stats.sigma = {sigma[0], sigma[1], sigma[2]};
  stats.rms_m = std::sqrt(enu_sum_sq.sum() / n);
  stats.mean_m = (enu_sum / n).norm();
  stats.mean_enu_m = enu_sum / n;
  stats.sigma_enu_m = (enu_sum_sq / n - stats.mean_enu_m.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  stats.horizontal_rms_m = std::sqrt(enu_sum_sq.head<2>().sum() / n);
  return stats;
}

}  // namespace eocal::calib
