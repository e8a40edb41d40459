#include "eocal/calib/pipeline/calibrate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>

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

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// Poses that differ by less than a metre and a hundredth of a degree are
// one; counted up to `enough`.
std::size_t DistinctPoses(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                          std::size_t enough) {
  std::set<std::array<long long, 8>> poses;
  const double per_rad = 100 * geo::kDegPerRad, per_m_rad = 6.4e6;  // ~1 m of latitude
  for (const std::size_t i : set) {
    const geo::Sighting& s = problem.observations[i].sighting;
    poses.insert({std::llround(s.lat_rad * per_m_rad), std::llround(s.lon_rad * per_m_rad),
                  std::llround(s.height_m), std::llround(s.roll_rad * per_rad),
                  std::llround(s.pitch_rad * per_rad), std::llround(s.yaw_rad * per_rad),
                  std::llround(s.gimbal_azimuth_rad * per_rad),
                  std::llround(s.gimbal_pitch_rad * per_rad)});
    if (poses.size() >= enough) break;
  }
  return poses.size();
}

CalibrationProblem Subset(const CalibrationProblem& problem, const std::vector<std::size_t>& set) {
  CalibrationProblem sub;
  sub.targets = problem.targets;
  sub.has_motion = problem.has_motion;
  sub.observations.reserve(set.size());
  for (const std::size_t i : set) sub.observations.push_back(problem.observations[i]);
  return sub;
}

// Leaves the tie targets marked left out of `set`: their sightings go.
void RemoveLeftOut(const CalibrationProblem& problem, const std::vector<TiePlacement>& ties,
                   std::vector<std::size_t>& set) {
  std::vector<char> left_out(problem.targets.size(), 0);
  for (const TiePlacement& t : ties) left_out[t.target] = t.left_out.empty() ? 0 : 1;
  std::erase_if(set, [&](std::size_t i) { return left_out[problem.observations[i].target] != 0; });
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

// The solve set and the held-out routes.
void SplitRoutes(const CalibrationProblem& problem, const CalibrateOptions& options,
                 CalibrationResult& result) {
  for (const std::string& route : options.holdout_routes) {
    const bool present = std::any_of(problem.observations.begin(), problem.observations.end(),
                                     [&](const Observation& o) { return o.route == route; });
    if (!present) throw InputError("--holdout-routes: no sighting has route '" + route + "'");
  }
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const bool held_out =
        std::find(options.holdout_routes.begin(), options.holdout_routes.end(),
                  problem.observations[i].route) != options.holdout_routes.end();
    (held_out ? result.holdout_set : result.solve_set).push_back(i);
  }
}

// Geometry that cannot determine the free terms is refused, with what to fly.
void RefuseUndeterminedGeometry(const CalibrationProblem& problem, const CalibrateOptions& options,
                                const CalibrationResult& result) {
  const ParameterLayout& free = options.sensor.free;
  if (free.empty()) throw InputError("nothing to estimate: name at least one term");
  if (options.method == Method::kLinear && !(free == ParameterLayout::PaperAngles())) {
    throw InputError("the linear method (the paper's) estimates exactly the five angles; " +
                     free.Keys() + " needs the nonlinear method");
  }
  if (const std::string why = geo::WhyMotionIsNeeded(geo::TermSetOf(free.terms()), options.sensor.values);
      !why.empty() && !problem.has_motion) {
    throw InputError(why +
                     ", which needs the sightings' velocity and attitude rates (the vel_north_mps, vel_east_mps, "
                     "vel_down_mps, roll_rate_dps, pitch_rate_dps, yaw_rate_dps columns)");
  }
  const std::size_t poses = DistinctPoses(problem, result.solve_set, 3);
  const std::size_t needed = std::max<std::size_t>(3, (free.size() + 2) / 3);
  if (result.solve_set.size() < needed || poses < 3) {
    throw CalibrationError(
        "the solve set has " + std::to_string(result.solve_set.size()) + " sightings from " +
        std::to_string(poses) + " distinct platform poses; " + std::to_string(free.size()) +
        " terms need at least " + std::to_string(needed) +
        " sightings from 3 or more different poses, and many more to be determined well: " +
        kWhatToFly);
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
      // beyond the outlier threshold).
      double chi_square = 0;
      for (const double x : all.whitened_squared) chi_square += x;
      const double dof = 3.0 * all.whitened_squared.size() - options.sensor.free.size();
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

}  // namespace

std::vector<std::size_t> ControlPointSightings(const CalibrationProblem& problem, const std::vector<std::size_t>& set) {
  std::vector<std::size_t> control;
  for (const std::size_t i : set) {
    if (!problem.targets[problem.observations[i].target].is_tie()) control.push_back(i);
  }
  return control;
}

std::vector<geo::Geodetic> TargetPositions(const CalibrationProblem& problem, const CalibrationResult& result) {
  std::vector<geo::Geodetic> at;
  for (const Target& p : problem.targets) at.push_back(p.position);
  for (const TiePlacement& t : result.tie_placements) at[t.target] = t.position;
  for (const TieTarget& t : result.tie_targets) at[t.target] = t.position;
  return at;
}

CalibrationResult Calibrate(const CalibrationProblem& problem, const CalibrateOptions& options) {
  CalibrationResult result;
  SplitRoutes(problem, options, result);
  const bool has_ties = std::any_of(problem.targets.begin(), problem.targets.end(),
                                    [](const Target& p) { return p.is_tie(); });
  if (has_ties && options.method == Method::kLinear) {
    throw InputError("tie targets are solved for in the bundle: they need the nonlinear method (both or nonlinear)");
  }
  RefuseUndeterminedGeometry(problem, options, result);
  const SensorConfig& config = options.sensor;
  const ParameterLayout& free = config.free;
  const int threads = options.nonlinear.num_threads;
  const geo::SensorVector noise_at = NoisePropagatedAt(config.values);

  // Validation is over the control points' sightings.
  const ValidationSets validation =
      has_ties ? ValidationSets{ControlPointSightings(problem, result.solve_set), ControlPointSightings(problem, result.holdout_set)}
               : ValidationSets{result.solve_set, result.holdout_set};
  const geo::SensorVector before = geo::SensorVector::Zero();
  result.fit_before = Validate(problem, validation.fit, before, threads);
  result.holdout_before = Validate(problem, validation.holdout, before, threads);

  // The problem the bundle solves: a copy only when routes are held out or
  // tie targets are placed.
  CalibrationProblem solve_storage;
  const CalibrationProblem* solve_problem = &problem;
  std::vector<Eigen::Matrix3d> covariances;
  auto build_solve_problem = [&] {
    if (result.holdout_set.empty() && !has_ties) {
      solve_problem = &problem;
    } else {
      solve_storage = Subset(problem, result.solve_set);
      for (const TiePlacement& t : result.tie_placements) solve_storage.targets[t.target].position = t.position;
      solve_problem = &solve_storage;
    }
    covariances = ObservationCovariances(*solve_problem, options.noise, noise_at, threads);
  };
  if (!has_ties) build_solve_problem();

  // The paper's linear estimate of the five angles, the other terms held:
  // the seed of the free angles, and an estimate of its own when the five
  // angles are exactly what is estimated. With tie targets, from the
  // control points' sightings alone, when they determine the angles.
  const bool paper_problem = free == ParameterLayout::PaperAngles();
  geo::SensorVector seed = config.values;
  bool linear_sound = false;
  const bool any_angle_free = std::any_of(geo::kPaperAngles.begin(), geo::kPaperAngles.end(),
                                          [&](geo::Term t) { return free.Contains(t); });
  if (any_angle_free && !(has_ties && validation.fit.empty())) {
    LinearOptions linear = options.linear;
    linear.num_threads = threads;
    CalibrationProblem control_only;
    std::vector<Eigen::Matrix3d> control_covariances;
    if (has_ties) {
      control_only = Subset(problem, validation.fit);
      control_covariances = ObservationCovariances(control_only, options.noise, noise_at, threads);
    }
    result.linear_summary = has_ties ? EstimateLinear(control_only, control_covariances, linear, config.values)
                                     : EstimateLinear(*solve_problem, covariances, linear, config.values);
    const bool finite = result.linear_summary.angles_rad.allFinite();
    if (!has_ties && result.linear_summary.rank == 0) {
      throw CalibrationError("the sightings determine none of the installation angles: " +
                             std::string(kWhatToFly));
    }
    if (!has_ties && !finite) {
      throw CalibrationError(
          "the linear estimate is not finite: the sightings do not determine the angles");
    }
    linear_sound = paper_problem && result.linear_summary.rank == 5 &&
                   result.linear_summary.covariance_rad2.allFinite() && finite;
    if (!has_ties || linear_sound) seed = SeedFromLinear(config, result.linear_summary.angles_rad);
  }
  if (has_ties) {
    // Placed with the seed; the ones left out take their sightings with them.
    result.tie_placements = PlaceTieTargets(problem, result.solve_set, seed, options.tie_targets);
    RemoveLeftOut(problem, result.tie_placements, result.solve_set);
    RemoveLeftOut(problem, result.tie_placements, result.holdout_set);
    if (result.solve_set.empty()) {
      throw CalibrationError("no sighting is left to solve from: every tie target is left out (" +
                             problem.targets[result.tie_placements.front().target].id + ": " +
                             result.tie_placements.front().left_out + ")");
    }
    RefuseUndeterminedGeometry(problem, options, result);
    build_solve_problem();
  }
  const CalibrationProblem& solve = *solve_problem;
  // Shared by the nonlinear solve and the model check's bundles.
  const std::shared_ptr<const PreparedObservations> whitened =
      PrepareObservations(solve, covariances, options.nonlinear.num_threads);

  auto linear_report = [&] {
    return ReportOf(problem, validation, WithPaperAngles(config.values, result.linear_summary.angles_rad),
                    ParameterLayout::PaperAngles(), result.linear_summary.covariance_rad2, threads);
  };
  if (paper_problem && options.method != Method::kNonlinear && (!has_ties || linear_sound)) {
    result.linear = linear_report();
  }

  // The nonlinear estimate; with the linear method alone, an evaluation at
  // the linear estimate for the observability analysis.
  NonlinearOptions nonlinear_options = options.nonlinear;
  if (options.method == Method::kLinear) {
    nonlinear_options.loss = Loss::kNone;
    nonlinear_options.max_iterations = 0;
  }
  std::vector<std::string> prior_warnings;  // after the observability's, below
  for (const geo::Term t : config.prior.terms) {
    if (!free.Contains(t)) {
      prior_warnings.push_back("the prior on " + std::string(geo::KeyOf(t)) + " (" + config.prior.source +
                                ") is ignored: " + std::string(geo::KeyOf(t)) + " is not estimated in this run");
    }
  }
  NonlinearSummary nonlinear = EstimateNonlinear(whitened, config, seed, nonlinear_options);
  for (Outlier& o : nonlinear.outliers) o.observation = result.solve_set[o.observation];
  for (int i = 0; options.method != Method::kLinear && i < nonlinear.prior_share.size(); ++i) {
    if (nonlinear.prior_share[i] > options.prior_share_warning) {
      const geo::Term t = free.term(i);
      prior_warnings.push_back(
          "the std of " + std::string(geo::KeyOf(t)) + " is set by its prior (" +
          (config.prior.On(free).terms.end() !=
                   std::find(config.prior.On(free).terms.begin(), config.prior.On(free).terms.end(), t)
               ? config.prior.source
               : std::string("the default prior")) +
          "), not measured by this flight: " + Format("%.0f", 100 * nonlinear.prior_share[i]) +
          " % of its information came from the prior");
    }
  }
  if (nonlinear.usable && !nonlinear.converged && nonlinear.failure.empty() &&
      nonlinear_options.max_iterations > 0) {
    nonlinear.failure = "Ceres did not converge within " + std::to_string(options.nonlinear.max_iterations) +
                        " iterations (" + nonlinear.solver_report + ")";
  }
  const bool nonlinear_failed = options.method != Method::kLinear &&
                                (!nonlinear.usable || !nonlinear.converged || !nonlinear.covariance_computed);
  if (nonlinear_failed) {
    if (!linear_sound) {
      // A solve that wanders along a direction the sightings do not
      // determine fails to converge: say which, from its information.
      std::string undetermined;
      if (nonlinear.information.allFinite() && !nonlinear.information.isZero(0.0)) {
        const Observability o = AnalyseObservability(nonlinear.information, free, nonlinear.values, options.observability);
        for (const std::string& w : o.warnings) undetermined += "; " + w;
      }
      throw CalibrationError("the nonlinear solve failed (" + nonlinear.failure + ")" +
                             (paper_problem ? " and the linear estimate is not sound either"
                                            : ", and the linear method cannot estimate " + free.Keys()) +
                             (undetermined.empty() ? std::string()
                                                   : "; the sightings do not determine every term" + undetermined));
    }
    result.nonlinear_failure = nonlinear.failure;
    if (!result.linear) result.linear = linear_report();
  } else if (options.method != Method::kLinear) {
    result.nonlinear = ReportOf(problem, validation, nonlinear.values, free, nonlinear.covariance, threads);
    if (has_ties) CollectTieTargets(problem, solve, nonlinear, result);
  }

  // What the data determine: the nonlinear solve's information, or (linear
  // only, or failed) the linear covariance's inverse.
  const EstimateReport& chosen = result.chosen();
  const Eigen::MatrixXd information =
      (nonlinear.information.allFinite() && !nonlinear.information.isZero(0.0)) ||
              result.linear_summary.covariance_rad2.rows() != chosen.layout.size()
          ? nonlinear.information
          : Eigen::MatrixXd(result.linear_summary.covariance_rad2.completeOrthogonalDecomposition().pseudoInverse());
  result.observability = AnalyseObservability(information, chosen.layout, chosen.values, options.observability);

  std::vector<std::string>& warnings = result.warnings;
  warnings = result.observability.warnings;
  if (has_ties) {
    WarnLeftOut(problem, result.tie_placements, warnings);
    if (validation.fit.empty()) {
      warnings.push_back(
          "no control point in the solve: the calibration rests on tie targets alone, which fix the terms only "
          "through their sightings' disagreement (no absolute position), so nothing here is validated against "
          "the ground; what they leave undetermined is named above" +
          std::string(any_angle_free ? "; the paper's linear estimate needs control points and was not computed" : ""));
    } else if (any_angle_free && !linear_sound && paper_problem) {
      warnings.push_back("the control points' sightings alone do not determine the five angles: the paper's linear "
                         "estimate was not computed, and the solve started from the held values");
    }
  }
  warnings.insert(warnings.end(), prior_warnings.begin(), prior_warnings.end());
  if (!result.nonlinear_failure.empty()) {
    warnings.insert(warnings.begin(),
                    "the nonlinear estimate failed: " + result.nonlinear_failure +
                        "; this file holds the linear estimate (the paper's), whose std is the "
                        "linear sandwich covariance");
  }
  if (nonlinear.rank_deficient) {
    warnings.push_back(
        "the information matrix is singular to within " +
        Format("%.0e", options.nonlinear.null_space_tolerance) +
        " of its largest eigenvalue: along the directions named above the data determine "
        "nothing, and the std there reflects only the nonlinear solve's default prior (" +
        Format("%.0f", options.nonlinear.default_prior_sizes) +
        " characteristic sizes: 10 deg for an angle; the linear std there is meaningless)");
  }
  if (result.nonlinear) {
    WarnVarianceFactor(nonlinear, options, warnings);
    // With tie targets the linear estimate uses the control points' sightings
    // only: its difference from the bundle's is not on the bundle's scale.
    if (result.linear && !has_ties) CrossCheck(result, options, warnings);
  }
  if (!nonlinear.outliers.empty() && result.nonlinear) {
    warnings.push_back(std::to_string(nonlinear.outliers.size()) + " of " +
                       std::to_string(result.solve_set.size()) +
                       " sightings are outliers (chi-square above " +
                       Format("%.3f", options.nonlinear.outlier_chi_square) +
                       ", 3 dof) and are listed under outliers");
  }
  result.nonlinear_summary = std::move(nonlinear);
  // The check needs whitened residuals: none when the nonlinear solve failed.
  if (options.check_model && result.nonlinear_failure.empty()) CheckTheModel(whitened, seed, options, result);
  return result;
}

}  // namespace eocal::calib
