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
};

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
