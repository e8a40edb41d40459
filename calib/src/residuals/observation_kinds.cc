// The parts of the observation kinds that are not templates.
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "eocal/calib/residuals/angle_only_sighting.h"
#include "eocal/calib/residuals/image_observation.h"

namespace eocal::calib {

void AcrossTheLineOfSight(const Eigen::Vector3d& platform_in_ecef_m, const geo::EnuFrame& frame,
                          Eigen::Matrix<double, 3, 2>& across_enu, double& distance_m) {
  const Eigen::Vector3d to_target = -frame.EnuFromEcef(platform_in_ecef_m);  // platform -> target, ENU
  distance_m = to_target.norm();
  const Eigen::Vector3d u = to_target / distance_m;
  Eigen::Vector3d first = u.cross(Eigen::Vector3d::UnitZ());
  // Straight down (or up) every horizontal direction is across: east.
  if (first.norm() < 1e-6) first = Eigen::Vector3d::UnitX() - u.x() * u;
  first.normalize();
  across_enu.col(0) = first;
  across_enu.col(1) = u.cross(first);
}

geo::MeasurementsJacobian JacobianAtDistance(const geo::Sighting& s, double distance_m, const geo::EnuFrame& frame,
                                             const geo::SensorVector& at) {
  geo::Sighting at_distance = s;
  at_distance.range_m = distance_m;
  geo::SensorVector without_laser = at;
  for (const geo::TermInfo& row : geo::kTerms) {
    if (row.effect == geo::TermEffect::kRange) geo::At(without_laser, row.term) = 0;
  }
  geo::MeasurementsJacobian j = TargetJacobianInEnu(at_distance, frame, without_laser);
  j.col(geo::IndexOf(geo::Quantity::kRange)).setZero();
  return j;
}

Eigen::Matrix3d CovarianceAtDistance(const geo::Sighting& s, double distance_m, const geo::EnuFrame& frame,
                                     const geo::SensorVector& at, const SightingNoise& noise) {
  const geo::MeasurementsJacobian j = JacobianAtDistance(s, distance_m, frame, at);
  return j * noise.sigma.cwiseAbs2().asDiagonal() * j.transpose();
}

namespace {

// The imaging frame at the logged geometry, and the target in it.
struct LoggedView {
  Eigen::Matrix3d enu_from_view;
  Eigen::Vector3d target_in_view;
};

LoggedView LoggedViewOf(const geo::Sighting& s, const geo::EnuFrame& frame) {
  const Eigen::Vector3d platform = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const geo::ViewInEcef<double> view = geo::CorrectedViewInEcef(geo::GeometryOf(s, platform), geo::SensorModel());
  const Eigen::Matrix3d enu_from_ecef = frame.ecef_from_enu().transpose();
  return {enu_from_ecef * view.ecef_from_view,
          view.ecef_from_view.transpose() * (frame.origin_in_ecef_m() - view.origin_m)};
}

// Observation i's measurement (CalibrationProblem::images beside the
// observations).
const ImagePoint& ImageOf(const CalibrationProblem& p, std::size_t i) {
  if (i >= p.images.size()) {
    throw std::logic_error("an image observation needs its ImagePoint in CalibrationProblem::images");
  }
  return p.images[i];
}

}  // namespace

void ImageObservation::Prepare(const CalibrationProblem& p, std::size_t i, const geo::EnuFrame& frame,
                               ObservationExtras& extras) {
  extras.image = ImageOf(p, i);
  const LoggedView v = LoggedViewOf(p.observations[i].sighting, frame);
  extras.distance_m = v.target_in_view.norm();
  // e = f [x / z, y / z]: de/dp = f / z^2 [z, 0, -x; 0, z, -y], p = V^T (target - origin).
  const double f = extras.image.focal_length_px, z = v.target_in_view.z();
  Eigen::Matrix<double, 2, 3> projection;
  projection << z, 0, -v.target_in_view.x(), 0, z, -v.target_in_view.y();
  extras.image_target_jacobian = f / (z * z) * projection * v.enu_from_view.transpose();
}

Eigen::Matrix3d ImageObservation::Covariance(const CalibrationProblem& p, std::size_t i, const geo::EnuFrame& frame,
                                             const geo::SensorVector& at, const SightingNoise& noise) {
  const ImagePoint& image = ImageOf(p, i);
  const LoggedView v = LoggedViewOf(p.observations[i].sighting, frame);
  const double distance = v.target_in_view.norm(), z = v.target_in_view.z();
  const Eigen::Matrix3d s = CovarianceAtDistance(p.observations[i].sighting, distance, frame, at, noise);
  const Eigen::Matrix<double, 3, 2> axes = v.enu_from_view.leftCols<2>();
  const double scale = image.focal_length_px / z;
  Eigen::Matrix3d out = Eigen::Matrix3d::Zero();
  out.topLeftCorner<2, 2>() = scale * scale * axes.transpose() * s * axes +
                              image.sigma_px * image.sigma_px * Eigen::Matrix2d::Identity();
  return out;
}

geo::MeasurementsJacobian ImageObservation::MeasurementJacobian(const CalibrationProblem& p, std::size_t i,
                                                                const geo::EnuFrame& frame,
                                                                const geo::SensorVector& at) {
  const ImagePoint& image = ImageOf(p, i);
  const LoggedView v = LoggedViewOf(p.observations[i].sighting, frame);
  const double distance = v.target_in_view.norm(), z = v.target_in_view.z();
  const Eigen::Matrix<double, 3, 2> axes = v.enu_from_view.leftCols<2>();
  geo::MeasurementsJacobian e = geo::MeasurementsJacobian::Zero();
  e.topRows<2>() = image.focal_length_px / z * axes.transpose() *
                   JacobianAtDistance(p.observations[i].sighting, distance, frame, at);
  return e;
}

}  // namespace eocal::calib
