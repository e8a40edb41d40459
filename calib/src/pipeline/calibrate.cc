#include "eocal/calib/pipeline/calibrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/QR>

#include "eocal/geo/input_error.h"

namespace eocal::calib {

namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// One warning per tie target left out, the first `named` of them; then one
// for the rest (the calibration file lists every one).
void WarnLeftOut(const CalibrationProblem& problem, const std::vector<TiePlacement>& ties,
                 std::vector<std::string>& warnings, std::size_t named = 20) {
  std::size_t count = 0;
  for (const TiePlacement& t : ties) {
    if (t.left_out.empty()) continue;
    if (++count <= named) {
      warnings.push_back("tie target " + problem.targets[t.target].id + " is left out: " + t.left_out);
    }
  }
  if (count > named) {
    warnings.push_back(std::to_string(count - named) + " more tie targets are left out (" + std::to_string(count) +
                       " in all), each listed with why under tie_targets_left_out");
  }
}

// The validation sets: the sightings of control points (a tie target has
// no position to validate against).
struct ValidationSets {
  std::vector<std::size_t> fit, holdout;
};

EstimateReport ReportOf(const CalibrationProblem& problem, const ValidationSets& sets,
                        const geo::SensorVector& values, const ParameterLayout& layout,
                        const Eigen::MatrixXd& covariance, int threads) {
  EstimateReport r;
  r.values = values;
  r.layout = layout;
  r.covariance = covariance;
  r.fit_after = Validate(problem, sets.fit, values, threads);
  r.holdout_after = Validate(problem, sets.holdout, values, threads);
  return r;
}

// The tie targets the nonlinear solve placed, from its offsets at the
// placed positions of `solve`; one none of whose sightings it kept is
// marked left out instead.
void CollectTieTargets(const CalibrationProblem& problem, const CalibrationProblem& solve,
                       const NonlinearSummary& nonlinear, CalibrationResult& result) {
  std::vector<int> placement_of(solve.targets.size(), -1);
  for (std::size_t t = 0; t < result.tie_placements.size(); ++t) {
    placement_of[result.tie_placements[t].target] = static_cast<int>(t);
  }
  std::vector<std::size_t> outliers(solve.targets.size(), 0);
  for (const Outlier& o : nonlinear.outliers) ++outliers[problem.observations[o.observation].target];
  for (const AdjustedTarget& a : nonlinear.adjusted_targets) {
    const Target& p = solve.targets[a.target];
    if (!p.is_tie()) continue;
    TiePlacement& placement = result.tie_placements[placement_of[a.target]];
    if (outliers[a.target] >= placement.sightings) {
      placement.left_out = "every one of its " + std::to_string(placement.sightings) +
                           " sightings is an outlier to the solve (a moving target, or one id given to two features?)";
      continue;
    }
    TieTarget& tie = result.tie_targets.emplace_back();
    tie.target = a.target;
    tie.position = geo::GeodeticFromEcef(geo::EnuFrame(p.position).EcefFromEnu(a.shift_enu_m));
    tie.covariance_enu_m2 = a.covariance_enu_m2;  // the frame at the placed position: within 1e-5 rad of the solved one's
    tie.sightings = placement.sightings;
    tie.outliers = outliers[a.target];
  }
}

void WarnVarianceFactor(const NonlinearSummary& nonlinear, const CalibrateOptions& options,
                        std::vector<std::string>& warnings) {
  const double f = nonlinear.variance_factor;
  const double dof = static_cast<double>(nonlinear.degrees_of_freedom);
  const double band = options.variance_factor_sigmas * std::sqrt(2.0 / std::max(dof, 1.0));
  if (std::abs(f - 1) <= band) return;
  warnings.push_back(
      Format("variance factor %.3f (expected 1 +/- %.3f for %.0f degrees of freedom): ", f, band, dof) +
      (f > 1 ? "the residuals are larger than the noise model predicts (too small a noise model, "
               "or unmodelled error); the std may be optimistic by a factor " +
                   Format("%.2f", std::sqrt(f))
             : std::string("the residuals are smaller than the noise model predicts; the std is "
                           "pessimistic")));
}

// The linear and nonlinear five-angle estimates, compared where the data
// determine them.
void CrossCheck(const CalibrationResult& result, const CalibrateOptions& options,
                std::vector<std::string>& warnings) {
  const ParameterLayout& layout = result.nonlinear->layout;
  // Along a direction the data does not determine both estimates are
  // arbitrary; compare what is determined: the difference with its
  // components along the weak directions (scaled coordinates) removed.
  const Eigen::VectorXd typical = layout.TypicalSizes();
  Eigen::VectorXd z = (layout.Gather(result.linear->values) - layout.Gather(result.nonlinear->values))
                          .cwiseQuotient(typical);
  for (const WeakDirection& w : result.observability.weak_directions) z -= w.direction.dot(z) * w.direction;
  const Eigen::VectorXd d = z.cwiseProduct(typical);
  std::string differences;
  for (int i = 0; i < layout.size(); ++i) {
    const double sigma = std::sqrt(result.nonlinear->covariance(i, i));
    if (sigma > 0 && std::abs(d[i]) > options.cross_check_sigmas * sigma) {
      differences += (differences.empty() ? "" : ", ") + std::string(geo::KeyOf(layout.term(i))) +
                     " by " + FormatTermValue(layout.term(i), d[i]) +
                     Format(" (%.1f sigma)", std::abs(d[i]) / sigma);
    }
  }
  if (differences.empty()) return;
  warnings.push_back("the linear and nonlinear estimates differ by more than " +
                     Format("%.0f", options.cross_check_sigmas) + " sigma: " + differences +
                     (result.observability.weak_directions.empty()
                          ? std::string()
                          : std::string(" (outside the poorly determined directions)")) +
                     "; errors this large break the paper's small-angle model, trust the nonlinear "
                     "estimate");
}

// The model check of the chosen estimate, and, when the robust solve set
// aside too many sightings, the same on all of them with the plain loss;
// a warning for each term the data call for, and for the model failure.
void CheckTheModel(const std::shared_ptr<const PreparedObservations>& solve, const geo::SensorVector& seed,
                   const CalibrateOptions& options, CalibrationResult& result) {
  const NonlinearSummary& nonlinear = *result.nonlinear_summary;
  const EstimateReport& chosen = result.chosen();
  std::vector<bool> kept = nonlinear.used;
  if (kept.size() != solve->size()) kept.assign(solve->size(), true);
  for (const Outlier& o : nonlinear.outliers) {
    const auto at = std::lower_bound(result.solve_set.begin(), result.solve_set.end(), o.observation);
    kept[at - result.solve_set.begin()] = false;
  }
  const double f = nonlinear.variance_factor > 0 ? nonlinear.variance_factor : 1.0;
  ModelCheckOptions check_options = options.model_check;
  check_options.num_threads = options.nonlinear.num_threads;
  const std::vector<double> offsets = result.nonlinear ? nonlinear.target_offsets : std::vector<double>{};
  result.model_check = CheckModel(solve, chosen.values, chosen.layout, kept, f, check_options, offsets);

  const double share = static_cast<double>(nonlinear.outliers.size()) / std::max<std::size_t>(1, result.solve_set.size());
  if (options.nonlinear.loss != Loss::kNone && share > options.model_failure_share) {
    result.warnings.push_back(
        std::to_string(nonlinear.outliers.size()) + " of " + std::to_string(result.solve_set.size()) + " sightings (" +
        Format("%.0f", 100 * share) + " %) are beyond the outlier threshold: more than " +
        Format("%.0f", 100 * options.model_failure_share) +
        " % is a model failure, not outliers (a term the model is missing, or a wrong noise model); the model "
        "check below also ran on every sighting with the plain loss");
    NonlinearOptions plain = options.nonlinear;
    plain.loss = Loss::kNone;
    plain.compute_covariance = false;
    const NonlinearSummary all = EstimateNonlinear(solve, options.sensor, seed, plain);
    if (all.usable) {
      // The variance factor of every sighting (the summary's leaves out those
      // beyond the outlier threshold): their rows less the free terms.
      double chi_square = 0, rows = 0;
      for (std::size_t i = 0; i < all.whitened_squared.size(); ++i) {
        chi_square += all.whitened_squared[i];
        rows += RowsOf(solve->kind[i]);
      }
      const double dof = rows - options.sensor.free.size();
      result.model_check_all_sightings =
          CheckModel(solve, all.values, options.sensor.free, std::vector<bool>(solve->size(), true),
                     dof > 0 ? chi_square / dof : 1.0, check_options, all.target_offsets);
      result.model_check_all_sightings->sightings = "all, plain loss";
    }
  }
  // With too many set aside, the kept sightings are a truncated sample (the
  // tail the loss cut off inflates nothing, the variance factor reads low):
  // the check on every sighting is the one to trust, and the only one named.
  const ModelCheck& trusted = result.model_check_all_sightings ? *result.model_check_all_sightings
                                                              : *result.model_check;
  for (const TermCheck* t : trusted.Flagged()) {
    result.warnings.push_back("the model is missing a term" +
                              (trusted.sightings == "kept" ? std::string() : " (every sighting, plain loss)") +
                              ": " + DescribeFlag(*t, chosen.layout));
  }
}

// The seed stage's options, from calibrate's.
SeedOptions SeedOptionsOf(const CalibrateOptions& options) {
  SeedOptions seed;
  seed.linear = options.linear;
  seed.ties = options.tie_targets;
  seed.num_threads = options.nonlinear.num_threads;
  return seed;
}

// What the nonlinear stage is asked: with the linear method alone, an
// evaluation at the linear estimate for the observability analysis.
NonlinearOptions NonlinearOptionsOf(const CalibrateOptions& options) {
  NonlinearOptions nonlinear = options.nonlinear;
  if (options.method == Method::kLinear) {
    nonlinear.loss = Loss::kNone;
    nonlinear.max_iterations = 0;
  }
  return nonlinear;
}

// The priors on terms not estimated, and the terms whose std the priors
// set: warned after the observability's.
std::vector<std::string> PriorWarnings(const CalibrateOptions& options, const NonlinearSummary& nonlinear) {
  const SensorConfig& config = options.sensor;
  const ParameterLayout& free = config.free;
  std::vector<std::string> warnings;
  for (const geo::Term t : config.prior.terms) {
    if (!free.Contains(t)) {
      warnings.push_back("the prior on " + std::string(geo::KeyOf(t)) + " (" + config.prior.source +
                         ") is ignored: " + std::string(geo::KeyOf(t)) + " is not estimated in this run");
    }
  }
  const std::vector<geo::Term> covered = config.prior.On(free).terms;
  for (int i = 0; options.method != Method::kLinear && i < nonlinear.prior_share.size(); ++i) {
    if (nonlinear.prior_share[i] <= options.prior_share_warning) continue;
    const geo::Term t = free.term(i);
    const bool user = std::find(covered.begin(), covered.end(), t) != covered.end();
    warnings.push_back("the std of " + std::string(geo::KeyOf(t)) + " is set by its prior (" +
                       (user ? config.prior.source : std::string("the default prior")) +
                       "), not measured by this flight: " + Format("%.0f", 100 * nonlinear.prior_share[i]) +
                       " % of its information came from the prior");
  }
  return warnings;
}

// The nonlinear estimate kept, or, where it failed and the linear one is
// sound, the linear one with the failure said; where neither is, the
// calibration cannot be done (CalibrationError, naming what the
// observations do not determine).
void AcceptTheNonlinearEstimate(const CalibrationProblem& problem, const ValidationSets& validation,
                                const SolveInputs& solve, const CalibrateOptions& options, bool linear_sound,
                                NonlinearSummary& nonlinear, CalibrationResult& result) {
  const ParameterLayout& free = options.sensor.free;
  const int threads = options.nonlinear.num_threads;
  if (nonlinear.usable && !nonlinear.converged && nonlinear.failure.empty() && options.method != Method::kLinear &&
      options.nonlinear.max_iterations > 0) {
    nonlinear.failure = "Ceres did not converge within " + std::to_string(options.nonlinear.max_iterations) +
                        " iterations (" + nonlinear.solver_report + ")";
  }
  const bool failed = options.method != Method::kLinear &&
                      (!nonlinear.usable || !nonlinear.converged || !nonlinear.covariance_computed);
  if (!failed) {
    if (options.method == Method::kLinear) return;
    result.nonlinear = ReportOf(problem, validation, nonlinear.values, free, nonlinear.covariance, threads);
    if (HasTieTargets(problem)) CollectTieTargets(problem, solve.problem(), nonlinear, result);
    return;
  }
  if (!linear_sound) {
    // A solve that wanders along a direction the observations do not
    // determine fails to converge: say which, from its information.
    std::string undetermined;
    if (nonlinear.information.allFinite() && !nonlinear.information.isZero(0.0)) {
      const Observability o = AnalyseObservability(nonlinear.information, free, nonlinear.values, options.observability);
      for (const std::string& w : o.warnings) undetermined += "; " + w;
    }
    throw CalibrationError("the nonlinear solve failed (" + nonlinear.failure + ")" +
                           (free == ParameterLayout::PaperAngles()
                                ? " and the linear estimate is not sound either"
                                : ", and the linear method cannot estimate " + free.Keys()) +
                           (undetermined.empty() ? std::string()
                                                 : "; the sightings do not determine every term" + undetermined));
  }
  result.nonlinear_failure = nonlinear.failure;
  if (!result.linear) {
    result.linear = ReportOf(problem, validation, WithPaperAngles(options.sensor.values, result.linear_summary.angles_rad),
                             ParameterLayout::PaperAngles(), result.linear_summary.covariance_rad2, threads);
  }
}

// What the data determine: the nonlinear solve's information, or (linear
// only, or failed) the linear covariance's inverse.
Observability WhatIsDetermined(const CalibrationResult& result, const NonlinearSummary& nonlinear,
                               const ObservabilityOptions& options) {
  const EstimateReport& chosen = result.chosen();
  const Eigen::MatrixXd information =
      (nonlinear.information.allFinite() && !nonlinear.information.isZero(0.0)) ||
              result.linear_summary.covariance_rad2.rows() != chosen.layout.size()
          ? nonlinear.information
          : Eigen::MatrixXd(result.linear_summary.covariance_rad2.completeOrthogonalDecomposition().pseudoInverse());
  return AnalyseObservability(information, chosen.layout, chosen.values, options);
}

// The tie targets' warnings: the ones left out, and a calibration from tie
// targets alone or whose control points do not determine the angles.
void WarnTieTargets(const CalibrationProblem& problem, const ValidationSets& validation,
                    const CalibrateOptions& options, bool linear_sound, CalibrationResult& result) {
  std::vector<std::string>& warnings = result.warnings;
  const ParameterLayout& free = options.sensor.free;
  const bool any_angle_free = std::any_of(geo::kPaperAngles.begin(), geo::kPaperAngles.end(),
                                          [&](geo::Term t) { return free.Contains(t); });
  WarnLeftOut(problem, result.tie_placements, warnings);
  if (validation.fit.empty()) {
    warnings.push_back(
        "no control point in the solve: the calibration rests on tie targets alone, which fix the terms only "
        "through their sightings' disagreement (no absolute position), so nothing here is validated against "
        "the ground; what they leave undetermined is named above" +
        std::string(any_angle_free ? "; the paper's linear estimate needs control points and was not computed" : ""));
  } else if (any_angle_free && !linear_sound && free == ParameterLayout::PaperAngles()) {
    warnings.push_back("the control points' sightings alone do not determine the five angles: the paper's linear "
                       "estimate was not computed, and the solve started from the held values");
  }
}

// Every warning but the model check's, in the order a user reads them:
// what is determined, the tie targets, the priors, the fit.
void Warn(const CalibrationProblem& problem, const ValidationSets& validation, const CalibrateOptions& options,
          bool linear_sound, const NonlinearSummary& nonlinear, CalibrationResult& result) {
  std::vector<std::string>& warnings = result.warnings;
  warnings = result.observability.warnings;
  const bool has_ties = HasTieTargets(problem);
  if (has_ties) WarnTieTargets(problem, validation, options, linear_sound, result);
  const std::vector<std::string> priors = PriorWarnings(options, nonlinear);
  warnings.insert(warnings.end(), priors.begin(), priors.end());
  if (!result.nonlinear_failure.empty()) {
    warnings.insert(warnings.begin(), "the nonlinear estimate failed: " + result.nonlinear_failure +
                                          "; this file holds the linear estimate (the paper's), whose std is the "
                                          "linear sandwich covariance");
  }
  if (nonlinear.rank_deficient) {
    warnings.push_back("the information matrix is singular to within " +
                       Format("%.0e", options.nonlinear.null_space_tolerance) +
                       " of its largest eigenvalue: along the directions named above the data determine "
                       "nothing, and the std there reflects only the nonlinear solve's default prior (" +
                       Format("%.0f", options.nonlinear.default_prior_sizes) +
                       " characteristic sizes: 10 deg for an angle; the linear std there is meaningless)");
  }
  if (!result.nonlinear) return;
  WarnVarianceFactor(nonlinear, options, warnings);
  // With tie targets the linear estimate uses the control points' sightings
  // only: its difference from the bundle's is not on the bundle's scale.
  // Nor with noise correlated in time: the linear estimate takes the
  // sightings as independent, so its difference from the generalised
  // least-squares one has no scale from either's std.
  if (result.linear && !has_ties && !options.noise.IsCorrelated()) CrossCheck(result, options, warnings);
  if (!nonlinear.outliers.empty()) {
    warnings.push_back(std::to_string(nonlinear.outliers.size()) + " of " + std::to_string(result.solve_set.size()) +
                       " sightings are outliers (chi-square above " +
                       Format("%.3f", options.nonlinear.outlier_chi_square) + ", 3 dof) and are listed under outliers");
  }
}

// The residual check for errors correlated in time, and its warning: what
// it found, what it does to the std, and what to give.
// On the sightings the solve kept (its outliers still indexed in the solve
// set); nothing when it has no residuals.
std::optional<CorrelationInTime> TestCorrelationInTime(const SolveInputs& solve, const NonlinearSummary& nonlinear) {
  if (nonlinear.decorrelated.size() != solve.problem().observations.size()) return std::nullopt;
  std::vector<bool> kept = nonlinear.used;
  for (const Outlier& o : nonlinear.outliers) kept[o.observation] = false;
  return CheckCorrelationInTime(solve.problem(), nonlinear.decorrelated, kept);
}

void WarnCorrelationInTime(const CalibrateOptions& options, CalibrationResult& result) {
  if (!result.correlation_in_time || !result.correlation_in_time->significant) return;
  const CorrelationInTime& check = *result.correlation_in_time;
  const bool correlated = options.noise.IsCorrelated();
  result.warnings.push_back(
      Format("the residuals of sightings consecutive in time are correlated in time (lag-1 correlation %.2f over ",
             check.lag1) +
      std::to_string(check.pairs) + " pairs in " + std::to_string(check.passes) +
      Format(" passes, z = %.1f): ", check.z) +
      "every std here is likely optimistic by a factor of about " + Format("%.1f", check.optimism) +
      ", and the model check, which takes the residuals as independent, may name terms that are not there. "
      "Either the POS's errors wander in time while the noise file " +
      (correlated ? std::string("gives them too short a correlation time")
                  : std::string("calls them independent")) +
      " (give each POS column's correlation_time_s in the noise file, format eocal-noise/2, docs/formats.md, "
      "and run calibrate again with --noise), or the model misses a systematic error (estimate the term the "
      "model check names, if it still does)");
}

}  // namespace

std::vector<geo::Geodetic> TargetPositions(const CalibrationProblem& problem, const CalibrationResult& result) {
  std::vector<geo::Geodetic> at;
  for (const Target& p : problem.targets) at.push_back(p.position);
  for (const TiePlacement& t : result.tie_placements) at[t.target] = t.position;
  for (const TieTarget& t : result.tie_targets) at[t.target] = t.position;
  return at;
}

CalibrationResult Calibrate(const CalibrationProblem& problem, const CalibrateOptions& options) {
  CalibrationResult result;
  ObservationSets sets = SplitRoutes(problem, options.holdout_routes);
  const bool has_ties = HasTieTargets(problem);
  if (has_ties && options.method == Method::kLinear) {
    throw InputError("tie targets are solved for in the bundle: they need the nonlinear method (both or nonlinear)");
  }
  RefuseUndeterminedGeometry(problem, sets.solve, options.sensor, options.method);
  const int threads = options.nonlinear.num_threads;
  // Validation is over the control points' sightings.
  const ValidationSets validation =
      has_ties ? ValidationSets{ControlPointSightings(problem, sets.solve), ControlPointSightings(problem, sets.holdout)}
               : ValidationSets{sets.solve, sets.holdout};
  result.fit_before = Validate(problem, validation.fit, geo::SensorVector::Zero(), threads);
  result.holdout_before = Validate(problem, validation.holdout, geo::SensorVector::Zero(), threads);

  const SolveInputs solve = PrepareSolve(problem, sets, options.sensor, options.noise, SeedOptionsOf(options));
  result.solve_set = sets.solve;
  result.holdout_set = sets.holdout;
  result.linear_summary = solve.seed.linear;
  result.tie_placements = solve.seed.ties;
  // The linear estimate is one of the results when it estimates what is asked.
  const bool paper_problem = options.sensor.free == ParameterLayout::PaperAngles();
  const bool linear_sound = paper_problem && solve.seed.linear_sound;
  if (paper_problem && options.method != Method::kNonlinear && (!has_ties || linear_sound)) {
    result.linear = ReportOf(problem, validation, WithPaperAngles(options.sensor.values, result.linear_summary.angles_rad),
                             ParameterLayout::PaperAngles(), result.linear_summary.covariance_rad2, threads);
  }

  NonlinearSummary nonlinear =
      EstimateNonlinear(solve.observations, options.sensor, solve.seed.values, NonlinearOptionsOf(options));
  result.correlation_in_time = TestCorrelationInTime(solve, nonlinear);
  for (Outlier& o : nonlinear.outliers) o.observation = result.solve_set[o.observation];
  AcceptTheNonlinearEstimate(problem, validation, solve, options, linear_sound, nonlinear, result);
  result.observability = WhatIsDetermined(result, nonlinear, options.observability);
  Warn(problem, validation, options, linear_sound, nonlinear, result);
  WarnCorrelationInTime(options, result);
  result.nonlinear_summary = std::move(nonlinear);
  // The check needs whitened residuals: none when the nonlinear solve failed.
  if (options.check_model && result.nonlinear_failure.empty()) {
    if (options.nonlinear.on_stage) options.nonlinear.on_stage("model check");
    CheckTheModel(solve.observations, solve.seed.values, options, result);
  }
  result.solve_inputs = solve;
  return result;
}

}  // namespace eocal::calib
