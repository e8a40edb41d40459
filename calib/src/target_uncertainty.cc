#include "eocal/calib/target_uncertainty.h"

#include <ceres/jet.h>

#include "eocal/calib/circular_error.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/model.h"
#include "eocal/geo/units.h"
#include "target_jacobian_impl.h"

#include <algorithm>
#include <cmath>

namespace eocal::calib {

TargetErrorFigures ErrorFiguresOf(const Eigen::Matrix3d& covariance_enu_m2) {
  TargetErrorFigures f;
  f.sigma_enu_m = covariance_enu_m2.diagonal().cwiseMax(0.0).cwiseSqrt();
  f.ce90_m = Ce90(Eigen::Matrix2d(covariance_enu_m2.topLeftCorner<2, 2>()));
  f.le90_m = kLe90PerSigma * f.sigma_enu_m.z();
  return f;
}

TargetUncertainty::TargetUncertainty(const geo::SensorVector& values, const SightingNoise& noise,
                                     const ParameterLayout& estimated, const Eigen::MatrixXd& covariance)
    : values_(values),
      noise_variance_(noise.AsVector().cwiseAbs2()),
      estimated_(estimated),
      covariance_(covariance.rows() == estimated.size() && estimated.size() > 0 ? covariance : Eigen::MatrixXd()),
      active_(geo::NonzeroTerms(values)) {
  for (const geo::Term t : estimated_.terms()) active_[geo::IndexOf(t)] = true;
}

namespace {

// The 3 x K Jacobian of the target in ECEF with respect to the terms of
// `estimated`, by Jets of N >= K derivatives (the smallest of a few sizes:
// a Jet's cost grows with N).
template <int N>
Eigen::MatrixXd TermsJacobianInEcef(const geo::Sighting& s, const geo::SensorVector& values,
                                    const ParameterLayout& estimated, const geo::TermSet& active) {
  using Jet = ceres::Jet<double, N>;
  Eigen::Matrix<Jet, geo::kNumTerms, 1> terms = values.cast<Jet>();
  for (int i = 0; i < estimated.size(); ++i) terms[geo::IndexOf(estimated.term(i))].v[i] = 1;
  const geo::SensorModelT<Jet> model(terms, active);
  const Eigen::Vector3d platform = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const geo::Vector3<Jet> target = geo::TargetInEcef(geo::GeometryOf(s, platform), model);
  Eigen::MatrixXd j(3, estimated.size());
  for (int k = 0; k < 3; ++k) j.row(k) = target[k].v.head(estimated.size()).transpose();
  return j;
}

}  // namespace

Eigen::MatrixXd TargetUncertainty::TermsJacobianInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const {
  const int k = estimated_.size();
  const Eigen::MatrixXd j = k <= 5   ? TermsJacobianInEcef<5>(s, values_, estimated_, active_)
                            : k <= 9 ? TermsJacobianInEcef<9>(s, values_, estimated_, active_)
                                     : TermsJacobianInEcef<geo::kNumTerms>(s, values_, estimated_, active_);
  return frame.ecef_from_enu().transpose() * j;
}

namespace {

// Both Jacobians of the target (ENU in `frame`) in one pass through the
// model: the nine measurements' (derivatives 0-8) and the estimated terms'
// (9 on), N = 9 + at least their number.
template <int N>
void BothJacobians(const geo::Sighting& s, const geo::EnuFrame& frame, const geo::SensorVector& values,
                   const ParameterLayout& estimated, const geo::TermSet& active, Eigen::Matrix<double, 3, 9>& measurements,
                   Eigen::MatrixXd& terms_jacobian) {
  using Jet = ceres::Jet<double, N>;
  Eigen::Matrix<Jet, geo::kNumTerms, 1> terms = values.cast<Jet>();
  for (int i = 0; i < estimated.size(); ++i) terms[geo::IndexOf(estimated.term(i))].v[9 + i] = 1;
  const geo::Vector3<Jet> target = internal::TargetInEcefWithMeasurementDerivatives<N>(s, terms, active);
  Eigen::Matrix<double, 3, 9> m;
  Eigen::MatrixXd t(3, estimated.size());
  for (int k = 0; k < 3; ++k) {
    m.row(k) = target[k].v.template head<9>().transpose();
    t.row(k) = target[k].v.segment(9, estimated.size()).transpose();
  }
  const Eigen::Matrix3d enu_from_ecef = frame.ecef_from_enu().transpose();
  measurements = enu_from_ecef * m;
  terms_jacobian = enu_from_ecef * t;
}

}  // namespace

TargetUncertainty::Parts TargetUncertainty::CovarianceInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const {
  Parts parts;
  if (!has_calibration_covariance()) {
    const Eigen::Matrix<double, 3, 9> j = TargetJacobianInEnu(s, frame, values_);
    parts.noise = j * noise_variance_.asDiagonal() * j.transpose();
    return parts;
  }
  Eigen::Matrix<double, 3, 9> j;
  Eigen::MatrixXd a;
  const int k = estimated_.size();
  if (k <= 5) {
    BothJacobians<14>(s, frame, values_, estimated_, active_, j, a);
  } else if (k <= 9) {
    BothJacobians<18>(s, frame, values_, estimated_, active_, j, a);
  } else {
    BothJacobians<9 + geo::kNumTerms>(s, frame, values_, estimated_, active_, j, a);
  }
  parts.noise = j * noise_variance_.asDiagonal() * j.transpose();
  parts.calibration = a * covariance_ * a.transpose();
  return parts;
}

geo::Sighting ReferenceSighting(double range_m, double gimbal_pitch_deg, double heading_deg,
                                double gimbal_azimuth_deg) {
  geo::Sighting s;
  s.lat_rad = 45 * geo::kRadPerDeg;
  s.lon_rad = 125 * geo::kRadPerDeg;
  s.height_m = range_m * std::cos(gimbal_pitch_deg * geo::kRadPerDeg);
  s.yaw_rad = heading_deg * geo::kRadPerDeg;
  s.gimbal_azimuth_rad = gimbal_azimuth_deg * geo::kRadPerDeg;
  s.gimbal_pitch_rad = gimbal_pitch_deg * geo::kRadPerDeg;
  s.range_m = range_m;
  return s;
}

PredictedTargetError PredictTargetError(const TargetUncertainty& uncertainty, double range_m,
                                        double gimbal_pitch_deg, double grid_deg) {
  PredictedTargetError p;
  p.range_m = range_m;
  const geo::Geolocator geolocator(uncertainty.values());
  for (double heading = 0; heading < 360 - 1e-9; heading += grid_deg) {
    for (double azimuth = -180; azimuth < 180 - 1e-9; azimuth += grid_deg) {
      const geo::Sighting s = ReferenceSighting(range_m, gimbal_pitch_deg, heading, azimuth);
      const geo::EnuFrame frame(geo::GeodeticFromEcef(geolocator.LocateInEcef(s)));
      const TargetUncertainty::Parts parts = uncertainty.CovarianceInEnu(s, frame);
      const TargetErrorFigures all = ErrorFiguresOf(parts.total()), calibration = ErrorFiguresOf(parts.calibration);
      p.ce90_m = std::max(p.ce90_m, all.ce90_m);
      p.le90_m = std::max(p.le90_m, all.le90_m);
      p.calibration_ce90_m = std::max(p.calibration_ce90_m, calibration.ce90_m);
      p.calibration_le90_m = std::max(p.calibration_le90_m, calibration.le90_m);
    }
  }
  return p;
}

}  // namespace eocal::calib
