#include "eocal/calib/pipeline/verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "eocal/calib/checks/validation.h"
#include "eocal/calib/simulate/flight_plan.h"
#include "eocal/geo/measured_quantity.h"
#include "eocal/geo/wgs84.h"
#include "eocal/geo/geolocator.h"

namespace eocal::calib {

namespace {

using Status = CalibrationStatus;

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char text[400];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

std::string Distance(double m) { return m >= 10000 ? Format("%.1f km", m / 1000) : Format("%.1f m", m); }

const Advice kNoAdvice{};

std::vector<std::size_t> AllControlPointSightings(const CalibrationProblem& problem) {
  std::vector<std::size_t> all(problem.observations.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  return ControlPointSightings(problem, all);
}

// --- the inputs' explanations ---------------------------------------------

struct Explanation {
  double rms_m = 0;   ///< of the sightings explained (RMS hypotheses)
  double gain = 0;    ///< the error before over the error explained
  Finding finding;
  double clock_offset_s = 0;  ///< the clock's explanation: its offset
};

// The angle columns a file in radians would have put there: every value
// within a turn read as degrees, so within 2 pi / 57.3 rad internally.
std::vector<geo::Quantity> ColumnsThatMayBeRadians(const CalibrationProblem& problem, const std::vector<std::size_t>& set) {
  constexpr double kTurnReadAsDegrees = 2 * M_PI * M_PI / 180 + 1e-9;
  std::vector<geo::Quantity> columns;
  for (const geo::Quantity q : {geo::Quantity::kRoll, geo::Quantity::kPitch, geo::Quantity::kYaw, geo::Quantity::kGimbalAzimuth,
                           geo::Quantity::kGimbalPitch}) {
    bool all_within = !set.empty();
    bool any_nonzero = false;
    for (const std::size_t i : set) {
      const double v = problem.observations[i].sighting[q];
      all_within = all_within && std::abs(v) <= kTurnReadAsDegrees;
      any_nonzero = any_nonzero || v != 0;
    }
    if (all_within && any_nonzero) columns.push_back(q);
  }
  return columns;
}

std::string ColumnName(geo::Quantity q) { return std::string(geo::InfoOf(q).column); }

Explanation RadiansExplanation(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                               const std::vector<geo::Quantity>& columns, const geo::SensorVector& held, double before,
                               int threads) {
  CalibrationProblem converted = problem;
  for (const std::size_t i : set) {
    for (const geo::Quantity q : columns) converted.observations[i].sighting[q] *= 180 / M_PI;
  }
  Explanation e;
  e.rms_m = Validate(converted, set, held, threads).rms_m;
  e.gain = before / e.rms_m;
  std::string names;
  for (const geo::Quantity q : columns) names += (names.empty() ? "" : ", ") + ColumnName(q);
  e.finding.status = Status::kFailed;
  e.finding.cause = "the measurements' " + names + (columns.size() == 1 ? " looks" : " look") +
                    " to be in radians, not degrees (every value within a turn read as degrees; read as radians, "
                    "the sightings miss by " +
                    Distance(e.rms_m) + " before correction)";
  e.finding.advice.kind = Advice::Kind::kColumnsInRadians;
  for (const geo::Quantity q : columns) e.finding.advice.columns.push_back(ColumnName(q));
  e.finding.advice.action = "convert " + names + " to degrees and calibrate again";
  return e;
}

Explanation SwapExplanation(const CalibrationProblem& problem, const std::vector<std::size_t>& set, bool control_points,
                            const geo::SensorVector& held, double before, int threads) {
  CalibrationProblem swapped = problem;
  if (control_points) {
    for (Target& t : swapped.targets) {
      if (!t.is_tie()) std::swap(t.position.lat_rad, t.position.lon_rad);
    }
  } else {
    for (const std::size_t i : set) {
      geo::Sighting& s = swapped.observations[i].sighting;
      std::swap(s.lat_rad, s.lon_rad);
    }
  }
  Explanation e;
  // A swapped latitude beyond +/- 90 deg is no position at all.
  const bool valid = control_points
                         ? std::all_of(swapped.targets.begin(), swapped.targets.end(),
                                       [](const Target& t) { return std::abs(t.position.lat_rad) <= M_PI / 2; })
                         : std::all_of(set.begin(), set.end(), [&](std::size_t i) {
                             return std::abs(swapped.observations[i].sighting.lat_rad) <= M_PI / 2;
                           });
  e.rms_m = valid ? Validate(swapped, set, held, threads).rms_m : INFINITY;
  e.gain = before / e.rms_m;
  const std::string file = control_points ? "control points'" : "measurements'";
  e.finding.status = Status::kFailed;
  e.finding.cause = "the " + file + " lat_deg and lon_deg look swapped (with them swapped the sightings miss by " +
                    Distance(e.rms_m) + " before correction)";
  e.finding.advice.kind =
      control_points ? Advice::Kind::kSwapControlPointLatLon : Advice::Kind::kSwapMeasurementLatLon;
  e.finding.advice.action = "swap the names lat_deg and lon_deg in the " + file + " header and calibrate again";
  return e;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// A clock offset between the POS's log and the sensor's moves each target
// along the platform's velocity: its residual before correction is about
// -v dt. Medians, of each sighting's dt and of the errors before and with
// it removed: a sighting whose offset reaches into a turn, where the
// attitude has changed too, would swing a mean.
Explanation ClockExplanation(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                             const geo::SensorVector& held) {
  const geo::Geolocator geolocator(held);
  std::vector<Eigen::Vector3d> residual, velocity;
  std::vector<double> offsets, before;
  for (const std::size_t i : set) {
    const Observation& o = problem.observations[i];
    const Eigen::Vector3d v(o.sighting.vel_east_mps, o.sighting.vel_north_mps, -o.sighting.vel_down_mps);
    if (o.kind != ObservationKind::kRangedSighting || !(v.squaredNorm() > 1)) continue;
    const geo::EnuFrame frame(problem.targets[o.target].position);
    const Eigen::Vector3d r = frame.EnuFromEcef(geolocator.LocateInEcef(o.sighting));
    residual.push_back(r);
    velocity.push_back(v);
    offsets.push_back(-r.dot(v) / v.squaredNorm());
    before.push_back(r.norm());
  }
  Explanation e;
  e.gain = 0;
  if (residual.empty()) return e;
  const double dt = Median(offsets);
  e.clock_offset_s = dt;
  std::vector<double> after;
  for (std::size_t k = 0; k < residual.size(); ++k) after.push_back((residual[k] + velocity[k] * dt).norm());
  const double median_after = Median(after);
  e.gain = Median(before) / std::max(median_after, 1e-9);
  e.finding.status = Status::kFailed;
  // 18 s is GPS time less UTC (the leap seconds since 1980, from 2017).
  const bool leap_seconds = std::abs(std::abs(dt) - 18) < 1;
  e.finding.cause = Format("the POS's log and the sensor's look %.1f s apart in time: with the POS taken %.1f s ",
                           std::abs(dt), std::abs(dt)) +
                    (dt < 0 ? "earlier" : "later") +
                    " than logged (the targets moved along the platform's velocity) the median sighting misses by " +
                    Distance(median_after) + " instead of " + Distance(Median(before)) + " before correction" +
                    (leap_seconds ? "; 18 s is GPS time less UTC: one log is in GPS time, the other in UTC" : "");
  e.finding.advice.kind = Advice::Kind::kAction;
  e.finding.advice.action =
      Format("put both logs on one clock (add %.1f s to the events' time_s, or subtract it from the "
             "trajectory's) and join them again with eocal sightings; time_offset_s estimates a latency of "
             "milliseconds, not this",
             dt);
  return e;
}

// --- the result's findings ------------------------------------------------

// Each estimated term against what a mount, a lever arm, a rangefinder and
// a clock can be.
std::vector<Finding> ImplausibleValues(const EstimateReport& chosen, const VerdictOptions& options) {
  std::vector<Finding> findings;
  for (const geo::Term t : chosen.layout.terms()) {
    const geo::TermInfo& info = geo::InfoOf(t);
    const double value = geo::At(chosen.values, t) / info.internal_per_file_unit;
    double bound = 0;
    std::string what;
    if (info.unit == "deg") {
      bound = options.max_installation_angle_deg;
      what = "an installation angle";
    } else if (t == geo::Term::kRangeBias) {
      bound = options.max_range_bias_m;
      what = "a rangefinder's bias";
    } else if (t == geo::Term::kRangeScale) {
      bound = options.max_range_scale_ppm;
      what = "a rangefinder's scale error";
    } else if (t == geo::Term::kTimeOffset) {
      bound = options.max_time_offset_s;
      what = "a latency (a clock offset between the logs?)";
    } else if (info.unit == "m") {
      bound = options.max_lever_arm_m;
      what = "a lever arm on an aircraft";
    } else {
      continue;
    }
    if (std::abs(value) <= bound) continue;
    Finding& f = findings.emplace_back();
    f.status = Status::kFailed;
    f.cause = std::string(info.key) + " " + FormatTermValue(t, geo::At(chosen.values, t)) + " is not " + what +
              " (beyond " + Format("%g", bound) + " " + std::string(info.unit) +
              "): the inputs are wrong, not the mount";
    f.advice.kind = Advice::Kind::kAction;
    f.advice.action =
        "check the inputs: angle units (degrees), the lat_deg/lon_deg order, that the control points are the ones "
        "sighted and the file is this aircraft's (docs/formats.md)";
  }
  return findings;
}

// The estimated terms the flight does not measure: their information is
// the default prior's (a --prior of the user's setting a std is intended).
std::vector<Finding> UnmeasuredTerms(const CalibrationResult& result, const CalibrateOptions& options,
                                     const VerdictOptions& verdict_options) {
  if (!result.nonlinear_summary || options.method == Method::kLinear) return {};
  const NonlinearSummary& s = *result.nonlinear_summary;
  const std::vector<geo::Term> user = options.sensor.prior.On(s.layout).terms;
  std::string names;
  for (int i = 0; i < s.prior_share.size() && i < s.layout.size(); ++i) {
    const geo::Term t = s.layout.term(i);
    if (s.prior_share[i] <= verdict_options.max_default_prior_share) continue;
    if (std::find(user.begin(), user.end(), t) != user.end()) continue;
    names += (names.empty() ? "" : ", ") + std::string(geo::KeyOf(t));
  }
  if (names.empty()) return {};
  Finding f;
  f.status = Status::kFailed;
  f.cause = "the flight does not measure " + names + Format(": over %.0f %% of ", 100 * verdict_options.max_default_prior_share) +
            "their information is the solve's weak default prior, so their values and std are the prior's (" +
            std::to_string(result.solve_set.size()) + " sightings solved)";
  f.advice.kind = Advice::Kind::kAction;
  std::string hints;
  for (const std::string& h : HintsFor(result.observability)) hints += (hints.empty() ? "" : "; ") + h;
  f.advice.action = "fly a calibration that determines them (eocal plan on a scenario of it predicts the std before "
                    "flying)" + (hints.empty() ? std::string() : ": " + hints);
  return {f};
}

// The terms the model check names, and the advice: choose them with
// --estimate auto, unless that was the run.
Finding MissingTerms(const ModelCheck& trusted, const CalibrationResult& result, bool auto_estimate, Status status) {
  Finding f;
  f.status = status;
  std::string names;
  for (const TermCheck* t : trusted.Flagged()) names += (names.empty() ? "" : ", ") + std::string(geo::KeyOf(t->term));
  f.cause = "the model check names terms the model is missing: " + names;
  if (result.nonlinear_summary) {
    f.cause += Format(" (variance factor %.2f: the residuals are %.2fx what the noise predicts)",
                      result.nonlinear_summary->variance_factor,
                      std::sqrt(std::max(0.0, result.nonlinear_summary->variance_factor)));
  }
  if (!auto_estimate) {
    f.advice.kind = Advice::Kind::kRerun;
    f.advice.options = {{"--estimate", "auto"}};
    f.advice.action = "let the model check choose the terms the data call for and determine";
  } else {
    f.advice.kind = Advice::Kind::kAction;
    f.advice.action =
        "the terms it names could not be added (see 'left out' above): fly the geometry that separates them "
        "(eocal plan on a scenario of this flight says which), or check the noise file against the instruments";
  }
  return f;
}

void JudgeTheModel(const CalibrationResult& result, const CalibrateOptions& options, bool auto_estimate,
                   const VerdictOptions& verdict_options, std::vector<Finding>& findings) {
  if (!result.nonlinear_summary || !result.model_check) return;
  const NonlinearSummary& s = *result.nonlinear_summary;
  const double share = static_cast<double>(s.outliers.size()) / std::max<std::size_t>(1, result.solve_set.size());
  const ModelCheck& trusted = result.model_check_all_sightings ? *result.model_check_all_sightings : *result.model_check;
  const bool flagged = !trusted.Flagged().empty();
  if (options.nonlinear.loss != Loss::kNone && share > options.model_failure_share) {
    Finding f = flagged ? MissingTerms(trusted, result, auto_estimate, Status::kModelFailure) : Finding{};
    f.status = Status::kModelFailure;
    f.cause = std::to_string(s.outliers.size()) + " of " + std::to_string(result.solve_set.size()) +
              Format(" sightings (%.0f %%) are outliers: more than %.0f %% is a model failure, not outliers", 100 * share,
                     100 * options.model_failure_share) +
              (flagged ? "; " + f.cause : std::string("; the model check names no term (a wrong noise model?)"));
    if (!flagged) {
      f.advice.kind = Advice::Kind::kRerun;
      f.advice.options = {{"--estimate-noise", ""}};
      f.advice.action = "estimate the noise from the flight";
    }
    findings.push_back(f);
    return;
  }
  if (!flagged) return;
  // Not relaxed when the residuals are correlated in time: a term the model
  // misses correlates them too (a range bias alone on a flight of mounting
  // errors), so the correlation does not excuse a large variance factor.
  // Below it, the correlation is named first (JudgeTheWarnings).
  const bool large = s.variance_factor > verdict_options.model_failure_variance_factor;
  findings.push_back(MissingTerms(trusted, result, auto_estimate,
                                  large ? Status::kModelFailure : Status::kCalibratedWithWarnings));
}

// The warnings' findings: errors correlated in time, a variance factor
// off, a pair the flight does not separate, and any other warning.
void JudgeTheWarnings(const CalibrationResult& result, const CalibrateOptions& options,
                      std::vector<Finding>& findings) {
  if (result.correlation_in_time && result.correlation_in_time->significant) {
    // First among the warnings: it is also why the model check may name
    // terms (the check takes the residuals as independent).
    Finding f;
    f.cause = Format("the residuals are correlated in time (lag-1 correlation %.2f): every std is likely optimistic "
                     "by about %.1fx, and the terms the model check names may not be in the flight",
                     result.correlation_in_time->lag1, result.correlation_in_time->optimism);
    f.advice.kind = Advice::Kind::kAction;
    f.advice.action = options.noise.IsCorrelated()
                          ? "lengthen the noise file's correlation_time_s (docs/formats.md, noise) and calibrate again"
                          : "give each POS column's correlation_time_s in the noise file (format eocal-noise/2, "
                            "docs/formats.md) and calibrate again with --noise";
    findings.insert(findings.begin(), f);
  }
  for (const TermAlias& x : result.aliases) {
    Finding& f = findings.emplace_back();
    f.cause = std::string(geo::KeyOf(x.estimated)) + " holds only if " + std::string(geo::KeyOf(x.left_out)) +
              Format(" is zero: the flight cannot tell them apart (partial correlation %.3f): ", x.partial_correlation) +
              std::string(geo::KeyOf(x.left_out)) + " at " + FormatTermValue(x.left_out, geo::InfoOf(x.left_out).typical) +
              Format(", unseen by the model check, would move it by %.1f sigma", x.shift_sigmas);
    std::string hints;
    for (const std::string& h : HintsForTerms({x.estimated, x.left_out})) hints += (hints.empty() ? "" : "; ") + h;
    f.advice.kind = Advice::Kind::kAction;
    f.advice.action = hints;
  }
  if (!result.observability.weak_directions.empty()) {
    Finding& f = findings.emplace_back();
    f.cause = "the flight does not separate every term: " + result.observability.warnings.front();
    // What to fly, as plan says it for the same weak directions.
    std::string hints;
    for (const std::string& h : HintsFor(result.observability)) hints += (hints.empty() ? "" : "; ") + h;
    f.advice.kind = Advice::Kind::kAction;
    f.advice.action = hints + " (eocal plan on a scenario of the next flight predicts what it determines)";
  }
  if (findings.empty() && !result.warnings.empty()) {
    // A correlated pair whose combination is determined only informs: a
    // warning of another kind, if any, is the one to name.
    const std::vector<std::string>& informative = result.observability.warnings;
    auto first = std::find_if(result.warnings.begin(), result.warnings.end(), [&](const std::string& w) {
      return std::find(informative.begin(), informative.end(), w) == informative.end();
    });
    if (first == result.warnings.end()) first = result.warnings.begin();
    Finding& f = findings.emplace_back();
    f.cause = *first + (result.warnings.size() > 1
                            ? " (and " + std::to_string(result.warnings.size() - 1) + " more warnings, below)"
                            : std::string());
  }
}

Verdict Sorted(std::vector<Finding> findings) {
  std::stable_sort(findings.begin(), findings.end(),
                   [](const Finding& a, const Finding& b) { return a.status > b.status; });
  Verdict v;
  v.findings = std::move(findings);
  v.status = v.findings.empty() ? Status::kCalibrated : v.findings.front().status;
  return v;
}

}  // namespace

const char* StatusName(CalibrationStatus status) {
  switch (status) {
    case Status::kCalibrated: return "calibrated";
    case Status::kCalibratedWithWarnings: return "calibrated with warnings";
    case Status::kModelFailure: return "model failure";
    case Status::kFailed: return "failed";
  }
  return "failed";
}

std::optional<CalibrationStatus> StatusFromName(std::string_view name) {
  for (const Status s : {Status::kCalibrated, Status::kCalibratedWithWarnings, Status::kModelFailure, Status::kFailed}) {
    if (name == StatusName(s)) return s;
  }
  return std::nullopt;
}

const Advice& Verdict::advice() const { return findings.empty() ? kNoAdvice : findings.front().advice; }

const std::string& Verdict::cause() const {
  static const std::string kNone;
  return findings.empty() ? kNone : findings.front().cause;
}

std::vector<Finding> DiagnoseInputs(const CalibrationProblem& problem, const geo::SensorVector& held,
                                    const VerdictOptions& options) {
  const std::vector<std::size_t> set = AllControlPointSightings(problem);
  if (set.empty()) return {};
  const int threads = options.num_threads;
  const double before = Validate(problem, set, held, threads).rms_m;
  std::vector<Explanation> explanations;
  explanations.push_back(SwapExplanation(problem, set, true, held, before, threads));
  explanations.push_back(SwapExplanation(problem, set, false, held, before, threads));
  const std::vector<geo::Quantity> radians = ColumnsThatMayBeRadians(problem, set);
  // Every subset of them (at most 31): a level flight's roll and pitch in
  // degrees are within a turn too, so "all of them" would be wrong.
  for (unsigned subset = 1; subset < (1u << radians.size()); ++subset) {
    std::vector<geo::Quantity> columns;
    for (std::size_t k = 0; k < radians.size(); ++k) {
      if (subset & (1u << k)) columns.push_back(radians[k]);
    }
    explanations.push_back(RadiansExplanation(problem, set, columns, held, before, threads));
  }
  if (problem.has_motion) {
    // Below min_clock_offset_s an along-track mounting error (a pitch at a
    // height) moves the targets the same way: not offered.
    Explanation clock = ClockExplanation(problem, set, held);
    if (std::abs(clock.clock_offset_s) >= options.min_clock_offset_s) explanations.push_back(std::move(clock));
  }
  std::erase_if(explanations, [&](const Explanation& e) { return !(e.gain >= options.explanation_gain); });
  std::sort(explanations.begin(), explanations.end(),
            [](const Explanation& a, const Explanation& b) { return a.gain > b.gain; });
  // The best, and any other nearly as good (two faults at once); a
  // hypothesis far behind the best explains only part of what it does.
  std::vector<Finding> findings;
  for (Explanation& e : explanations) {
    if (2 * e.gain >= explanations.front().gain) findings.push_back(std::move(e.finding));
  }
  return findings;
}

Verdict JudgeCalibration(const CalibrationProblem& problem, const CalibrationResult& result,
                         const CalibrateOptions& options, bool auto_estimate, const VerdictOptions& verdict_options) {
  std::vector<Finding> findings;
  if (!result.nonlinear_failure.empty()) {
    Finding& f = findings.emplace_back();
    f.status = Status::kFailed;
    f.cause = "the nonlinear estimate failed: " + result.nonlinear_failure;
    // Not --method linear: the failure (a singular noise model, a solve
    // that wanders along what the flight does not determine) is in the
    // inputs, and the linear estimate's std would rest on the same.
    f.advice.kind = Advice::Kind::kAction;
    f.advice.action = "fix what the failure names and calibrate again (--write-failed writes the paper's linear "
                      "estimate, with status failed)";
  }
  const std::vector<Finding> implausible = ImplausibleValues(result.chosen(), verdict_options);
  findings.insert(findings.end(), implausible.begin(), implausible.end());
  const std::vector<Finding> unmeasured = UnmeasuredTerms(result, options, verdict_options);
  findings.insert(findings.end(), unmeasured.begin(), unmeasured.end());
  const double before = std::max(result.fit_before.rms_m, result.holdout_before.rms_m);
  if (before > verdict_options.gross_error_m) {
    Finding& f = findings.emplace_back();
    f.status = Status::kFailed;
    f.cause = "before correction the sightings miss their control points by " + Distance(before) +
              " (3-D RMS): no installation error of a few degrees does that";
    f.advice.kind = Advice::Kind::kAction;
    f.advice.action = "check that the control points are the ones sighted, the angle units (degrees) and the "
                      "lat_deg/lon_deg order (docs/formats.md)";
  }
  JudgeTheModel(result, options, auto_estimate, verdict_options, findings);
  Verdict verdict = Sorted(findings);
  if (verdict.status >= Status::kModelFailure) {
    // An explanation from the inputs is the cause, before what it did to the solve.
    VerdictOptions diagnosis = verdict_options;
    diagnosis.num_threads = options.nonlinear.num_threads;
    std::vector<Finding> explained = DiagnoseInputs(problem, options.sensor.values, diagnosis);
    if (!explained.empty()) {
      explained.insert(explained.end(), verdict.findings.begin(), verdict.findings.end());
      verdict = Sorted(explained);
    }
    return verdict;
  }
  JudgeTheWarnings(result, options, findings);
  return Sorted(findings);
}

Verdict FailedCalibration(const CalibrationProblem& problem, const geo::SensorVector& held, const std::string& what,
                          const VerdictOptions& options) {
  std::vector<Finding> findings = DiagnoseInputs(problem, held, options);
  Finding& f = findings.emplace_back();
  f.status = Status::kFailed;
  f.cause = what;
  return Sorted(findings);
}

}  // namespace eocal::calib
