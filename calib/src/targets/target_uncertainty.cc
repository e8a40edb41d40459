#include "eocal/calib/targets/target_uncertainty.h"

#include <ceres/jet.h>

#include "eocal/calib/targets/circular_error.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/model.h"
#include "eocal/geo/units.h"
#include "residuals/target_jacobian_impl.h"

#include <algorithm>
#include <memory>
#include <cmath>
#include <limits>

namespace eocal::calib {

TargetErrorFigures ErrorFiguresOf(const Eigen::Matrix3d& covariance_enu_m2) {
  TargetErrorFigures f;
  f.sigma_enu_m = covariance_enu_m2.diagonal().cwiseMax(0.0).cwiseSqrt();
  f.ce90_m = Ce90(Eigen::Matrix2d(covariance_enu_m2.topLeftCorner<2, 2>()));
  f.le90_m = kLe90PerSigma * f.sigma_enu_m.z();
  return f;
}

// The chain with the calibration's terms as Jets, built once: one model in
// the measurements' Jets, one whose derivatives are the estimated terms'
// (internal::MeasurementsJacobianInEcef, internal::TermsJacobianInEcef).
struct TargetUncertainty::Chain {
  virtual ~Chain() = default;
  /// The 3 x 9 Jacobian with respect to the measurements and the 3 x K one
  /// with respect to the estimated terms, of the target in ECEF.
  virtual void JacobiansInEcef(const geo::Sighting& s, const internal::GeometryPieces& pieces,
                               geo::MeasurementsJacobian& measurements, TermsJacobian& terms) const = 0;
};

namespace {

// N >= the number of estimated terms, the smallest of a few sizes (a Jet's
// cost grows with N; even sizes fill Eigen's two-double packets: five terms
// run faster as six); with none, N = 1 and no terms' pass.
template <int N>
class ChainOfSize final : public TargetUncertainty::Chain {
 public:
  using Jet = ceres::Jet<double, N>;
  ChainOfSize(const geo::SensorVector& values, const ParameterLayout& estimated, const geo::TermSet& active)
      : terms_(estimated.size()),
        measurements_model_(internal::MeasurementJetModel(values, active)),
        terms_model_(Seeded(values, estimated), active) {}

  // Flattened (target_jacobian_impl.h says why).
  EOCAL_FLATTEN_JET_CHAIN void JacobiansInEcef(const geo::Sighting& s, const internal::GeometryPieces& pieces,
                                               geo::MeasurementsJacobian& measurements,
                                               TargetUncertainty::TermsJacobian& terms) const override {
    measurements = internal::MeasurementsJacobianInEcef(s, pieces, measurements_model_);
    if (terms_ > 0) {
      terms = internal::TermsJacobianInEcef<N>(pieces.Values(s), terms_model_).leftCols(terms_);
    } else {
      terms.resize(3, 0);
    }
  }

 private:
  static geo::SensorVectorT<Jet> Seeded(const geo::SensorVector& values, const ParameterLayout& estimated) {
    geo::SensorVectorT<Jet> terms = values.cast<Jet>();
    for (int i = 0; i < estimated.size(); ++i) terms[geo::IndexOf(estimated.term(i))].v[i] = 1;
    return terms;
  }

  int terms_;
  geo::SensorModelT<internal::MeasurementJet> measurements_model_;
  geo::SensorModelT<Jet> terms_model_;
};

std::shared_ptr<const TargetUncertainty::Chain> ChainFor(const geo::SensorVector& values,
                                                         const ParameterLayout& estimated,
                                                         const geo::TermSet& active) {
  const int k = estimated.size();
  if (k == 0) return std::make_shared<ChainOfSize<1>>(values, estimated, active);
  if (k <= 6) return std::make_shared<ChainOfSize<6>>(values, estimated, active);
  if (k <= 10) return std::make_shared<ChainOfSize<10>>(values, estimated, active);
  return std::make_shared<ChainOfSize<geo::kNumTerms>>(values, estimated, active);
}

}  // namespace

TargetUncertainty::TargetUncertainty(const geo::SensorVector& values, const SightingNoise& noise,
                                     const ParameterLayout& estimated, const Eigen::MatrixXd& covariance)
    : values_(values), noise_sigma_(noise.sigma) {
  if (covariance.rows() == estimated.size() && estimated.size() > 0) {
    estimated_ = estimated;
    covariance_ = covariance;
    bounded_covariance_ = covariance;
  }
  // The chain carries the terms that are non-zero or estimated.
  geo::TermSet active = geo::NonzeroTerms(values);
  for (const geo::Term t : estimated_.terms()) active[geo::IndexOf(t)] = true;
  chain_ = ChainFor(values_, estimated_, active);
}

namespace {

TargetUncertainty::Jacobians InEnu(const geo::MeasurementsJacobian& measurements,
                                   const TargetUncertainty::TermsJacobian& terms,
                                   const geo::NoiseVector& noise_sigma, const geo::EnuFrame& frame) {
  const Eigen::Matrix3d enu_from_ecef = frame.ecef_from_enu().transpose();
  TargetUncertainty::Jacobians j;
  j.noise_scaled = enu_from_ecef * measurements * noise_sigma.asDiagonal();
  j.terms = enu_from_ecef * terms;
  return j;
}

}  // namespace

TargetUncertainty::Jacobians TargetUncertainty::JacobiansInEnu(const geo::Sighting& s,
                                                               const geo::EnuFrame& frame) const {
  geo::MeasurementsJacobian measurements;
  TermsJacobian terms;
  chain_->JacobiansInEcef(s, internal::GeometryPieces(s), measurements, terms);
  return InEnu(measurements, terms, noise_sigma_, frame);
}

geo::NoiseVector TargetUncertainty::SigmaOfRow(const geo::NoiseVector& row_sigma) const {
  geo::NoiseVector sigma = noise_sigma_;
  for (int q = 0; q < geo::kNumNoisy; ++q) {
    if (std::isfinite(row_sigma[q])) sigma[q] = row_sigma[q];
  }
  return sigma;
}

TargetUncertainty::Jacobians TargetUncertainty::JacobiansInEnu(const geo::Sighting& s, const geo::EnuFrame& frame,
                                                               const geo::NoiseVector& row_sigma) const {
  geo::MeasurementsJacobian measurements;
  TermsJacobian terms;
  chain_->JacobiansInEcef(s, internal::GeometryPieces(s), measurements, terms);
  return InEnu(measurements, terms, SigmaOfRow(row_sigma), frame);
}

TargetUncertainty::Located TargetUncertainty::LocateWithUncertainty(const geo::Sighting& s,
                                                                    const geo::Geolocator& geolocator) const {
  return LocateWithUncertainty(s, geolocator, geo::NoiseVector::Constant(std::numeric_limits<double>::quiet_NaN()));
}

TargetUncertainty::Located TargetUncertainty::LocateWithUncertainty(const geo::Sighting& s,
                                                                    const geo::Geolocator& geolocator,
                                                                    const geo::NoiseVector& row_sigma) const {
  const internal::GeometryPieces pieces(s);
  Located located;
  located.target_in_ecef_m = geolocator.LocateInEcef(pieces.Values(s));
  const geo::EnuFrame frame = geo::EnuFrame::AtEcef(located.target_in_ecef_m, located.target);
  geo::MeasurementsJacobian measurements;
  TermsJacobian terms;
  chain_->JacobiansInEcef(s, pieces, measurements, terms);
  located.covariance = PartsOf(InEnu(measurements, terms, SigmaOfRow(row_sigma), frame));
  return located;
}

Eigen::Matrix3d TargetUncertainty::CalibrationCovarianceOf(const TermsJacobian& terms) const {
  if (!has_calibration_covariance()) return Eigen::Matrix3d::Zero();
  return terms * bounded_covariance_ * terms.transpose();
}

TargetUncertainty::Parts TargetUncertainty::PartsOf(const Jacobians& j) const {
  Parts parts;
  parts.noise = j.noise_scaled * j.noise_scaled.transpose();
  parts.calibration = CalibrationCovarianceOf(j.terms);
  return parts;
}

TargetUncertainty::Parts TargetUncertainty::CovarianceInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const {
  return PartsOf(JacobiansInEnu(s, frame));
}

Eigen::MatrixXd TargetUncertainty::TermsJacobianInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const {
  return JacobiansInEnu(s, frame).terms;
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
