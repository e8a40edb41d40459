#include "eocal/calib/noise_model.h"

#include <ceres/jet.h>

#include <GeographicLib/Ellipsoid.hpp>
#include <cmath>

#include "eocal/geo/model.h"

#include "parallel.h"

namespace eocal::calib {

Eigen::Matrix<double, 3, 9> TargetJacobianInEnu(const geo::Sighting& s,
                                                const geo::EnuFrame& frame,
                                                const geo::SensorVector& terms) {
  using Jet = ceres::Jet<double, 9>;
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
  const double transverse_m =
      (wgs84.TransverseCurvatureRadius(lat_deg) + s.height_m) * std::cos(s.lat_rad);
  geo::Vector3<Jet> platform_in_ecef;
  for (int k = 0; k < 3; ++k) {
    platform_in_ecef[k] = Jet(at_platform.origin_in_ecef_m()[k]);
    platform_in_ecef[k].v[0] = meridional_m * ecef_from_enu(k, 1);
    platform_in_ecef[k].v[1] = transverse_m * ecef_from_enu(k, 0);
    platform_in_ecef[k].v[2] = ecef_from_enu(k, 2);
  }
  const geo::SensorModelT<Jet> model(terms.cast<Jet>().eval(), geo::NonzeroTerms(terms));
  const geo::Vector3<Jet> target = geo::TargetInEcef(sj, platform_in_ecef, model);
  Eigen::Matrix<double, 3, 9> target_jacobian_in_ecef;
  for (int k = 0; k < 3; ++k) target_jacobian_in_ecef.row(k) = target[k].v.transpose();
  return frame.ecef_from_enu().transpose() * target_jacobian_in_ecef;
}

Eigen::Matrix3d TargetCovarianceInEnu(const geo::Sighting& s, const geo::EnuFrame& frame,
                                      const geo::SensorVector& terms,
                                      const SightingNoise& noise, double extra_sigma_m) {
  const Eigen::Matrix<double, 3, 9> j = TargetJacobianInEnu(s, frame, terms);
  const Eigen::Matrix<double, 9, 1> variance = noise.AsVector().cwiseAbs2();
  return j * variance.asDiagonal() * j.transpose() +
         extra_sigma_m * extra_sigma_m * Eigen::Matrix3d::Identity();
}

std::vector<Eigen::Matrix3d> SightingCovariances(const CalibrationProblem& problem,
                                                 const SightingNoise& noise,
                                                 const geo::SensorVector& at, int threads) {
  std::vector<geo::EnuFrame> frames;
  for (const ControlPoint& p : problem.control_points) frames.emplace_back(p.position);
  std::vector<Eigen::Matrix3d> covariances(problem.observations.size());
  internal::ForEachChunk(covariances.size(), threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const Observation& o = problem.observations[i];
      covariances[i] = TargetCovarianceInEnu(o.sighting, frames[o.control_point], at, noise);
    }
  });
  return covariances;
}

}  // namespace eocal::calib
