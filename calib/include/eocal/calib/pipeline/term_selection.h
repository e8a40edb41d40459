// `calibrate --estimate auto`: start from the paper's five angles and add,
// one at a time, the term the model check finds the data call for most
// strongly, as long as the data can also determine it; re-solve after each.
#pragma once

#include <string>
#include <vector>

#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {

struct AutoEstimateOptions {
  /// A flagged term is added only while its multiple correlation with the
  /// terms already estimated stays below this (docs/geometry.md, the terms:
  /// 0.99), and, once re-solved, it is in no poorly determined direction (no
  /// new confounded pair); otherwise it is refused, saying why.
  double max_correlation = 0.99;
  /// A term added whose estimate a term left out, at its characteristic
  /// size, would move by more than this many of its standard deviations is
  /// named with that term (TermAlias, and a warning): the estimate holds
  /// only if the other is zero, and the flight to fly to tell them apart.
  double alias_warning_sigmas = 3;
};

/// The partial correlation of a term k with a term j given the terms S
/// estimated before k, from j's multiple correlations with S (`before`) and
/// with S and k (`after`): 1 - after^2 = (1 - before^2) (1 - r^2).
double PartialCorrelation(double before, double after);

/// How far a term j left out of the model, of size up to `size_j` and
/// unseen by the model check, moves the estimate of a term k added without
/// it, in standard deviations of k.
///
/// Estimating k without j moves k by r sqrt(V_j) b_j of its std, r their
/// partial correlation, 1 / sqrt(V_j) = `one_step_std_j` j's one-step std
/// before k was added, b_j its value. With k in the model, j's score test
/// has V_j (1 - r^2) left, so the check (chi-square `critical`, 1 dof)
/// misses j while |b_j| < sqrt(critical / (V_j (1 - r^2))). The largest
/// unseen move is therefore
///   min(r size_j / one_step_std_j, sqrt(critical) r / sqrt(1 - r^2)):
/// small when j is well measured apart from k (small r: the check would see
/// it), large only when k absorbs j. A flight at one speed puts
/// time_offset_s and lever_arm_x_m at r = 0.988, where a lever arm the check
/// cannot see moves the latency by up to 25 of its std.
double AliasShiftSigmas(double r, double one_step_std_j, double size_j, double critical);

/// One step of the path: the term added (none for the start), why, and how
/// geo-location fared after re-solving with it.
struct AutoStep {
  bool start = false;             ///< the five angles, before any term is added
  geo::Term term = geo::Term::kPosYaw;
  double score = 0, p_value = 1;  ///< the model check's, before it was added
  ValidationStatistics fit_after, holdout_after;
  std::size_t holdout_n = 0;      ///< sightings held out (0: judge by the fit)
};

struct AutoEstimate {
  CalibrationResult result;      ///< the final calibration (what the file holds)
  CalibrateOptions options;      ///< what it was solved with (the final free terms)
  std::vector<AutoStep> path;    ///< the start, then each term added, in order
  /// Terms the data called for but could not determine: "time_offset_s:
  /// correlation 0.9962 with lever_arm_x_m".
  std::vector<std::string> refused;
};

/// Runs the selection from `options` (its free terms are replaced by the
/// five angles to start; its held values are kept). Throws what Calibrate
/// throws for the start.
AutoEstimate EstimateAutomatically(const CalibrationProblem& problem, CalibrateOptions options,
                                   const AutoEstimateOptions& auto_options = {});

}  // namespace eocal::calib
