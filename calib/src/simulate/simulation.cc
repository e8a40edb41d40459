#include "eocal/calib/simulate/simulation.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "eocal/geo/pointing.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

geo::Sighting SightingOf(const geo::Sighting& pose, const Eigen::Vector3d& target_in_ecef_m,
                         const geo::SensorVector& truth) {
  const Eigen::Vector3d platform =
      geo::EcefFromGeodetic({pose.lat_rad, pose.lon_rad, pose.height_m});
  const geo::GimbalReading<double> reading =
      geo::PointAt(pose, platform, target_in_ecef_m, geo::SensorModelFrom(truth));
  geo::Sighting s = pose;
  s.gimbal_azimuth_rad = reading.gimbal_azimuth_rad;
  s.gimbal_pitch_rad = reading.gimbal_pitch_rad;
  s.range_m = reading.range_m;
  return s;
}

void AddNoise(const geo::SightingNoise& noise, std::mt19937_64& rng, geo::Sighting& s) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < geo::kNumNoisy; ++i) s[geo::kQuantities[i].quantity] += noise.sigma[i] * gauss(rng);
}

std::vector<geo::NoiseVector> DrawCorrelatedErrors(const std::vector<double>& time_s,
                                                   const geo::SightingNoise& noise, std::mt19937_64& rng) {
  std::vector<geo::NoiseVector> errors(time_s.size(), geo::NoiseVector::Zero());
  std::vector<std::size_t> order(time_s.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return time_s[a] < time_s[b]; });
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int q = 0; q < geo::kNumNoisy; ++q) {
    const double tau = noise.correlation_time_s[q], sigma = noise.sigma[q];
    if (tau <= 0) continue;
    double e = 0, t = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const double now = time_s[order[k]];
      if (k == 0) {
        e = sigma * gauss(rng);
      } else if (now > t) {
        const double a = std::exp(-(now - t) / tau);
        e = a * e + sigma * std::sqrt(std::max(0.0, 1 - a * a)) * gauss(rng);
      }
      t = now;
      errors[order[k]][q] = e;
    }
  }
  return errors;
}

}  // namespace eocal::calib
