#include "eocal/calib/target_uncertainty.h"

#include <ceres/jet.h>

#include "eocal/calib/circular_error.h"
#include "eocal/geo/model.h"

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

Eigen::MatrixXd TargetUncertainty::TermsJacobianInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const {
  using Jet = ceres::Jet<double, geo::kNumTerms>;
  Eigen::Matrix<Jet, geo::kNumTerms, 1> terms = values_.cast<Jet>();
  for (int i = 0; i < estimated_.size(); ++i) terms[geo::IndexOf(estimated_.term(i))].v[i] = 1;
  const geo::SensorModelT<Jet> model(terms, active_);
  const Eigen::Vector3d platform = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const geo::Vector3<Jet> target = geo::TargetInEcef(geo::GeometryOf(s, platform), model);
  Eigen::MatrixXd j(3, estimated_.size());
  for (int k = 0; k < 3; ++k) j.row(k) = target[k].v.head(estimated_.size()).transpose();
  return frame.ecef_from_enu().transpose() * j;
}

TargetUncertainty::Parts TargetUncertainty::CovarianceInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const {
  Parts parts;
  const Eigen::Matrix<double, 3, 9> j = TargetJacobianInEnu(s, frame, values_);
  parts.noise = j * noise_variance_.asDiagonal() * j.transpose();
  if (has_calibration_covariance()) {
    const Eigen::MatrixXd a = TermsJacobianInEnu(s, frame);
    parts.calibration = a * covariance_ * a.transpose();
  }
  return parts;
}

}  // namespace eocal::calib
