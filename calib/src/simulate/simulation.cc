#include "eocal/calib/simulate/simulation.h"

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

}  // namespace eocal::calib
