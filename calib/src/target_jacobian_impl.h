// The target's ECEF position as Jets whose first nine derivatives are with
// respect to the sighting's nine measurements (SightingT order): shared by
// the noise propagation (noise_model.cc, N = 9) and the per-target
// uncertainty (target_uncertainty.cc), which puts the calibration's terms'
// derivatives after them in one pass through the model.
#pragma once

#include <ceres/jet.h>

#include <GeographicLib/Ellipsoid.hpp>
#include <cmath>

#include "eocal/geo/model.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib::internal {

/// `terms`: the sensor terms as Jets (derivatives from 9 on, or none);
/// `active`: the terms the chain carries.
template <int N>
geo::Vector3<ceres::Jet<double, N>> TargetInEcefWithMeasurementDerivatives(
    const geo::Sighting& s, const Eigen::Matrix<ceres::Jet<double, N>, geo::kNumTerms, 1>& terms,
    const geo::TermSet& active) {
  static_assert(N >= 9, "the first nine derivatives are the measurements'");
  using Jet = ceres::Jet<double, N>;
  geo::SightingT<Jet> sj = s.Cast<Jet>();
  Jet* const fields[9] = {&sj.lat_rad,   &sj.lon_rad,   &sj.height_m,
                          &sj.roll_rad,  &sj.pitch_rad, &sj.yaw_rad,
                          &sj.gimbal_azimuth_rad, &sj.gimbal_pitch_rad, &sj.range_m};
  for (int i = 0; i < 9; ++i) fields[i]->v[i] = 1;

  // The platform position and its derivatives with respect to latitude,
  // longitude and height: along the local north, east and up axes, scaled by
  // the meridional and transverse radii of curvature (GeographicLib).
  const geo::Geodetic platform{s.lat_rad, s.lon_rad, s.height_m};
  const geo::EnuFrame at_platform(platform);
  const Eigen::Matrix3d& ecef_from_enu = at_platform.ecef_from_enu();
  const GeographicLib::Ellipsoid& wgs84 = GeographicLib::Ellipsoid::WGS84();
  const double lat_deg = s.lat_rad * geo::kDegPerRad;
  const double meridional_m = wgs84.MeridionalCurvatureRadius(lat_deg) + s.height_m;
  const double transverse_m = (wgs84.TransverseCurvatureRadius(lat_deg) + s.height_m) * std::cos(s.lat_rad);
  geo::Vector3<Jet> platform_in_ecef;
  for (int k = 0; k < 3; ++k) {
    platform_in_ecef[k] = Jet(at_platform.origin_in_ecef_m()[k]);
    platform_in_ecef[k].v[0] = meridional_m * ecef_from_enu(k, 1);
    platform_in_ecef[k].v[1] = transverse_m * ecef_from_enu(k, 0);
    platform_in_ecef[k].v[2] = ecef_from_enu(k, 2);
  }
  const geo::SensorModelT<Jet> model(terms, active);
  return geo::TargetInEcef(sj, platform_in_ecef, model);
}

}  // namespace eocal::calib::internal
