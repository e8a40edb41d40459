#include "eocal/calib/calibrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include <Eigen/QR>

#include "eocal/geo/input_error.h"

namespace eocal::calib {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kLinear:
      return "linear";
    case Method::kNonlinear:
      return "nonlinear";
    case Method::kBoth:
      return "both";
  }
  return "?";
}

namespace {

constexpr const char* kWhatToFly =
    "fly lines on both sides of each control point, in several headings, and sight it with "
    "gimbal azimuths spread around 45, 135, 225 and 315 degrees (the paper's section 4)";

// Poses that differ by less than a metre and a hundredth of a degree are one.
std::size_t DistinctPoses(const CalibrationProblem& problem, const std::vector<std::size_t>& set) {
  std::set<std::array<long long, 8>> poses;
  const double per_rad = 100 * geo::kDegPerRad, per_m_rad = 6.4e6;  // ~1 m of latitude
  for (const std::size_t i : set) {
    const geo::Sighting& s = problem.observations[i].sighting;
    poses.insert({std::llround(s.lat_rad * per_m_rad), std::llround(s.lon_rad * per_m_rad),
                  std::llround(s.height_m), std::llround(s.roll_rad * per_rad),
                  std::llround(s.pitch_rad * per_rad), std::llround(s.yaw_rad * per_rad),
                  std::llround(s.gimbal_azimuth_rad * per_rad),
                  std::llround(s.gimbal_pitch_rad * per_rad)});
  }
  return poses.size();
}

CalibrationProblem Subset(const CalibrationProblem& problem, const std::vector<std::size_t>& set) {
  CalibrationProblem sub;
  sub.control_points = problem.control_points;
  sub.lever_arm_in_body_m = problem.lever_arm_in_body_m;
  for (const std::size_t i : set) sub.observations.push_back(problem.observations[i]);
  return sub;
}

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

}  // namespace

CalibrationResult Calibrate(const CalibrationProblem& problem, const CalibrateOptions& options) {
  CalibrationResult result;
  for (const std::string& route : options.holdout_routes) {
    const bool present = std::any_of(problem.observations.begin(), problem.observations.end(),
                                     [&](const Observation& o) { return o.route == route; });
    if (!present) {
      throw InputError("--holdout-routes: no sighting has route '" + route + "'");
    }
  }
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const bool held_out =
        std::find(options.holdout_routes.begin(), options.holdout_routes.end(),
                  problem.observations[i].route) != options.holdout_routes.end();
    (held_out ? result.holdout_set : result.solve_set).push_back(i);
  }
  const std::size_t poses = DistinctPoses(problem, result.solve_set);
  if (result.solve_set.size() < 3 || poses < 3) {
    throw CalibrationError(
        "the solve set has " + std::to_string(result.solve_set.size()) + " sightings from " +
        std::to_string(poses) +
        " distinct platform poses; five installation angles need at least 3 sightings from "
        "different poses, and many more to be determined well: " + kWhatToFly);
  }

  // The solve set is a copy only when routes are held out.
  const CalibrationProblem held_out_removed =
      result.holdout_set.empty() ? CalibrationProblem{} : Subset(problem, result.solve_set);
  const CalibrationProblem& solve = result.holdout_set.empty() ? problem : held_out_removed;
  result.fit_before = Validate(problem, result.solve_set, geo::InstallationErrors::Zero());
  result.holdout_before = Validate(problem, result.holdout_set, geo::InstallationErrors::Zero());

  const std::vector<Eigen::Matrix3d> covariances = SightingCovariances(solve, options.noise);
  result.linear_summary = EstimateLinear(solve, covariances, options.linear);
  if (result.linear_summary.rank == 0) {
    throw CalibrationError("the sightings determine none of the installation angles: " +
                           std::string(kWhatToFly));
  }
  const bool linear_sound = result.linear_summary.rank == geo::kNumParameters &&
                            result.linear_summary.errors_rad.allFinite() &&
                            result.linear_summary.covariance_rad2.allFinite();
  auto linear_report = [&] {
    EstimateReport r;
    r.errors_rad = result.linear_summary.errors_rad;
    r.covariance_rad2 = result.linear_summary.covariance_rad2;
    r.fit_after = Validate(problem, result.solve_set, r.errors_rad);
    r.holdout_after = Validate(problem, result.holdout_set, r.errors_rad);
    return r;
  };
  if (!result.linear_summary.errors_rad.allFinite()) {
    throw CalibrationError("the linear estimate is not finite: the sightings do not determine the angles");
  }
  if (options.method != Method::kNonlinear) result.linear = linear_report();

  // The Fisher information for the observability analysis: the nonlinear
  // solve's, or (linear only) a whitened evaluation at the linear estimate.
  NonlinearOptions nonlinear_options = options.nonlinear;
  if (options.method == Method::kLinear) {
    nonlinear_options.loss = Loss::kNone;
    nonlinear_options.max_iterations = 0;
  }
  NonlinearSummary nonlinear =
      EstimateNonlinear(solve, covariances, result.linear_summary.errors_rad, nonlinear_options);
  for (Outlier& o : nonlinear.outliers) o.observation = result.solve_set[o.observation];
  if (nonlinear.usable && !nonlinear.converged && nonlinear.failure.empty()) {
    nonlinear.failure = "Ceres did not converge within " + std::to_string(options.nonlinear.max_iterations) +
                        " iterations (" + nonlinear.solver_report + ")";
  }
  const bool nonlinear_failed = options.method != Method::kLinear &&
                                (!nonlinear.usable || !nonlinear.converged || !nonlinear.covariance_computed);
  if (nonlinear_failed) {
    if (!linear_sound) {
      throw CalibrationError("the nonlinear solve failed (" + nonlinear.failure +
                             ") and the linear estimate is not sound either");
    }
    result.nonlinear_failure = nonlinear.failure;
    if (!result.linear) result.linear = linear_report();
  }
  if (options.method != Method::kLinear && !nonlinear_failed) {
    EstimateReport r;
    r.errors_rad = nonlinear.errors_rad;
    r.covariance_rad2 = nonlinear.covariance_rad2;
    r.fit_after = Validate(problem, result.solve_set, r.errors_rad);
    r.holdout_after = Validate(problem, result.holdout_set, r.errors_rad);
    result.nonlinear = r;
  }

  const EstimateReport& chosen = result.chosen();
  const Matrix5d information =
      nonlinear.information.allFinite() && !nonlinear.information.isZero(0.0)
          ? nonlinear.information
          : result.linear_summary.covariance_rad2.completeOrthogonalDecomposition().pseudoInverse();
  result.observability = AnalyseObservability(information, chosen.errors_rad, options.observability);
  result.warnings = result.observability.warnings;
  if (!result.nonlinear_failure.empty()) {
    result.warnings.insert(result.warnings.begin(),
                           "the nonlinear estimate failed: " + result.nonlinear_failure +
                               "; this file holds the linear estimate (the paper's), whose std is "
                               "the linear sandwich covariance");
  }
  if (nonlinear.rank_deficient) {
    result.warnings.push_back(
        "the information matrix is singular to within " +
        Format("%.0e", options.nonlinear.null_space_tolerance) +
        " of its largest eigenvalue: along the directions named above the data determine "
        "nothing, and std_deg there reflects only the nonlinear solve's " +
        Format("%.0f", options.nonlinear.prior_std_rad * geo::kDegPerRad) +
        " deg prior (the linear std there is meaningless)");
  }
  if (result.nonlinear) {
    const double f = nonlinear.variance_factor;
    const double dof = static_cast<double>(nonlinear.degrees_of_freedom);
    const double band = options.variance_factor_sigmas * std::sqrt(2.0 / std::max(dof, 1.0));
    if (std::abs(f - 1) > band) {
      result.warnings.push_back(
          Format("variance factor %.3f (expected 1 +/- %.3f for %.0f degrees of freedom): ", f,
                 band, dof) +
          (f > 1 ? "the residuals are larger than the noise model predicts (too small a noise "
                   "model, or unmodelled error); std_deg may be optimistic by a factor " +
                       Format("%.2f", std::sqrt(f))
                 : std::string("the residuals are smaller than the noise model predicts; "
                               "std_deg is pessimistic")));
    }
    if (result.linear) {
      // Along a direction the data does not determine both estimates are
      // arbitrary; compare what is determined: the difference with its
      // components along the weak directions removed.
      Vector5d d = result.linear->errors_rad - result.nonlinear->errors_rad;
      for (const WeakDirection& w : result.observability.weak_directions) {
        d -= w.direction.dot(d) * w.direction;
      }
      std::string differences;
      for (const geo::ParameterInfo& p : geo::kParameters) {
        const double sigma = std::sqrt(result.nonlinear->covariance_rad2(p.index, p.index));
        if (sigma > 0 && std::abs(d[p.index]) > options.cross_check_sigmas * sigma) {
          differences += (differences.empty() ? "" : ", ") + std::string(p.key) + " by " +
                         Format("%.4f deg (%.1f sigma)", d[p.index] * geo::kDegPerRad,
                                std::abs(d[p.index]) / sigma);
        }
      }
      if (!differences.empty()) {
        result.warnings.push_back(
            "the linear and nonlinear estimates differ by more than " +
            Format("%.0f", options.cross_check_sigmas) + " sigma: " + differences +
            (result.observability.weak_directions.empty()
                 ? std::string()
                 : std::string(" (outside the poorly determined directions)")) +
            "; errors this large break the paper's small-angle model, trust the nonlinear "
            "estimate");
      }
    }
  }
  if (!nonlinear.outliers.empty() && result.nonlinear) {
    result.warnings.push_back(std::to_string(nonlinear.outliers.size()) + " of " +
                              std::to_string(result.solve_set.size()) +
                              " sightings are outliers (chi-square above " +
                              Format("%.3f", options.nonlinear.outlier_chi_square) +
                              ", 3 dof) and are listed under outliers");
  }
  result.nonlinear_summary = std::move(nonlinear);
  return result;
}

}  // namespace eocal::calib
