#include "eocal/calib/checks/calibration_fit.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "eocal/calib/checks/validation.h"

namespace eocal::calib {

CalibrationFit TestCalibrationFit(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                                  const TargetUncertainty& uncertainty, const geo::Geolocator& geolocator,
                                  double variance_factor, const CalibrationFitOptions& options) {
  CalibrationFit fit;
  fit.variance_factor = variance_factor > 0 ? variance_factor : 1;
  geo::NoiseVector no_row_sigma;
  no_row_sigma.setConstant(std::numeric_limits<double>::quiet_NaN());
  double chi_square = 0;
  for (const std::size_t i : set) {
    const Observation& o = problem.observations[i];
    const Target& point = problem.targets[o.target];
    if (o.kind != ObservationKind::kRangedSighting || point.is_tie()) continue;
    const TargetUncertainty::Located located = uncertainty.LocateWithUncertainty(
        o.sighting, geolocator, problem.row_sigma.empty() ? no_row_sigma : problem.row_sigma[i]);
    const geo::EnuFrame frame(point.position);
    const Eigen::Vector3d r = frame.EnuFromEcef(located.target_in_ecef_m);
    // The covariance is in the frame at the target, the error in the one at
    // the point: tens of metres apart, 1e-5 rad, nothing at this scale.
    const Eigen::Matrix3d c = located.covariance.total() + point.sigma_m * point.sigma_m * Eigen::Matrix3d::Identity();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(c);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) continue;
    chi_square += r.dot(ldlt.solve(r));
    ++fit.n;
  }
  if (fit.n == 0) return fit;
  fit.mean_chi_square = chi_square / (3.0 * fit.n);
  fit.ratio = fit.mean_chi_square / fit.variance_factor;
  fit.rms_before_m = Validate(problem, set, geo::SensorVector::Zero()).rms_m;
  fit.rms_after_m = Validate(problem, set, geolocator.terms()).rms_m;
  fit.worse_than_none = fit.rms_after_m > fit.rms_before_m;
  fit.fits = !fit.worse_than_none && fit.ratio <= options.max_ratio;
  return fit;
}

}  // namespace eocal::calib
