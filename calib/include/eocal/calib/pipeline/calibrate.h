// The whole calibration: every stage of the pipeline (pipeline/solve.h),
// then the warnings that say what the result means: what is determined,
// the cross-check of the two estimates, the variance factor, outliers, the
// model check, and the statistics before and after correction.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "eocal/calib/checks/correlation_in_time.h"
#include "eocal/calib/checks/model_check.h"
#include "eocal/calib/checks/observability.h"
#include "eocal/calib/checks/validation.h"
#include "eocal/calib/estimators/linear_estimator.h"
#include "eocal/calib/estimators/nonlinear_estimator.h"
#include "eocal/calib/pipeline/solve.h"
#include "eocal/calib/pipeline/tie_targets.h"
#include "eocal/calib/sensor_config.h"

namespace eocal::calib {

struct CalibrateOptions {
  /// Which estimates to compute. kNonlinear and kBoth both solve linearly
  /// first (the seed); kBoth also reports the linear estimate.
  Method method = Method::kBoth;
  /// Which terms are estimated (default: the paper's five angles) and the
  /// values of the others (default: zero).
  SensorConfig sensor;
  /// Input noise of the sightings (default: the paper's Table 1).
  SightingNoise noise;
  /// Routes held out of the solve and used only to validate.
  std::vector<std::string> holdout_routes;
  /// When the free terms are the paper's five angles, the linear and
  /// nonlinear estimates are cross-checked: a difference of more than this
  /// many (nonlinear) standard deviations in any angle warns.
  double cross_check_sigmas = 3;
  /// The variance factor warns when outside 1 +/- this many standard
  /// deviations of its chi-square distribution (sqrt(2 / dof)); 3.29 is the
  /// two-sided 99.9 % point.
  double variance_factor_sigmas = 3.29;
  /// Run the model check (model_check.h) after the solve: which terms not
  /// estimated the data call for.
  bool check_model = true;
  ModelCheckOptions model_check;
  /// When the robust solve sets aside more than this share of the sightings
  /// it is a model failure, not outliers: a warning says so, and the model
  /// check also runs on every sighting with the plain loss, so that a
  /// missing term is named even when the rejection hid its sightings.
  double model_failure_share = 0.2;
  /// A term whose share of information from its prior (NonlinearSummary::
  /// prior_share) exceeds this gets a warning: its std is the prior's, not
  /// the flight's.
  double prior_share_warning = 0.5;
  /// Which tie targets (Target::tie) are worth their parameters.
  TieTargetOptions tie_targets;
  LinearOptions linear;
  /// nonlinear.num_threads is also the thread count of every other pass
  /// over the sightings (covariances, validation, the model check).
  NonlinearOptions nonlinear;
  ObservabilityOptions observability;
};

/// An estimate and how geo-location fares with it.
struct EstimateReport {
  /// Every term: the estimate of the free ones, the held values of the rest.
  geo::SensorVector values = geo::SensorVector::Zero();
  ParameterLayout layout;      ///< the estimated terms, the order of `covariance`
  Eigen::MatrixXd covariance;  ///< of the estimated terms (internal units^2)
  ValidationStatistics fit_after;      ///< on the solve set
  ValidationStatistics holdout_after;  ///< on the held-out routes (n = 0 if none)

  /// Each term's 1-sigma (internal units; 0 for a held term).
  geo::SensorVector Std() const { return StdOf(layout, covariance); }
};

/// An estimated term the flight cannot tell from one left out of the model:
/// its estimate holds only if the other is zero.
struct TermAlias {
  geo::Term estimated = geo::Term::kPosYaw;
  geo::Term left_out = geo::Term::kPosYaw;
  double partial_correlation = 0;  ///< of the two, given the terms estimated before `estimated`
  /// How far `left_out` at its characteristic size (geo::TermInfo::typical)
  /// would move `estimated`, in standard deviations of it: unseen by the
  /// model check once `estimated` absorbs it.
  double shift_sigmas = 0;
};

struct CalibrationResult {
  /// Indices into problem.observations. The sightings of a tie target left
  /// out are in neither set.
  std::vector<std::size_t> solve_set;
  std::vector<std::size_t> holdout_set;
  /// Every tie target, placed with the seed; the ones with a reason in
  /// left_out are not solved for (a warning names each).
  std::vector<TiePlacement> tie_placements;
  /// The tie targets solved for, in target order (when the nonlinear
  /// estimate is the chosen one).
  std::vector<TieTarget> tie_targets;
  LinearSummary linear_summary;          ///< computed whenever an angle is free (the seed)
  std::optional<NonlinearSummary> nonlinear_summary;
  /// When the method asks for it and the free terms are the paper's five
  /// angles (otherwise the linear estimate is only the nonlinear one's seed).
  std::optional<EstimateReport> linear;
  std::optional<EstimateReport> nonlinear;  ///< when the method asks for it
  ValidationStatistics fit_before, holdout_before;
  Observability observability;
  /// The model check of the chosen estimate on the sightings it kept.
  std::optional<ModelCheck> model_check;
  /// The same on every sighting with the plain loss, when the robust solve
  /// set aside more than model_failure_share of them.
  std::optional<ModelCheck> model_check_all_sightings;
  /// The residual check for errors correlated in time, on the kept
  /// sightings' decorrelated residuals (checks/correlation_in_time.h),
  /// when the nonlinear estimate was computed.
  std::optional<CorrelationInTime> correlation_in_time;
  std::vector<std::string> warnings;
  /// Set by --estimate auto (term_selection.h): the terms it added that the
  /// flight cannot tell from a term left out.
  std::vector<TermAlias> aliases;
  /// What the bundle solved: the seed and the solve set's prepared
  /// observations (its problem() may be the problem given to Calibrate,
  /// which must then outlive the reading).
  SolveInputs solve_inputs;
  /// Not empty when the nonlinear estimate was asked for and failed while the
  /// linear one is sound: the result then carries the linear estimate (a
  /// warning says why), and the program writes it but exits 1.
  std::string nonlinear_failure;

  /// The estimate the calibration file carries: the nonlinear one unless
  /// only the linear one was asked for.
  const EstimateReport& chosen() const { return nonlinear ? *nonlinear : *linear; }
  const char* chosen_method() const { return nonlinear ? "nonlinear" : "linear"; }
};

/// Each target's position after `result`: a control point's as given, a
/// tie target's solved one (its placed one when it was left out).
std::vector<geo::Geodetic> TargetPositions(const CalibrationProblem& problem, const CalibrationResult& result);

/// Calibrates from `problem`. With tie targets the paper's linear estimate
/// (and the seed) comes from the control points' sightings alone, or is
/// not computed when there are too few; the tie targets are placed with
/// that seed (PlaceTieTargets) and solved for in the bundle; the
/// validation statistics are over the control points' sightings. Throws CalibrationError when the solve set
/// cannot determine the terms (fewer sightings than the free terms need,
/// or fewer than 3 distinct platform poses), or when the nonlinear solve or
/// its covariance fails and the linear estimate is not sound either (see
/// nonlinear_failure), and eocal::InputError when a held-out route has no
/// sighting or the linear method is asked for terms other than the paper's
/// five angles. No estimate it returns holds a NaN or an infinity.
CalibrationResult Calibrate(const CalibrationProblem& problem, const CalibrateOptions& options);

}  // namespace eocal::calib
