// calibrate --estimate-noise: the calibration with the noise estimated from
// the flight. Solve with the noise given, estimate each group's factors at
// that solution (estimators/noise_components.h), solve again with the
// noise they give, and so on until no factor moves by more than
// converged_change; then the whole calibration (every check and warning)
// with the estimated noise, so that its std, variance factor, outlier test
// and model check are all under it.
#pragma once

#include <string>

#include "eocal/calib/estimators/noise_components.h"
#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {

struct NoiseEstimationOptions {
  NoiseComponentOptions components;
  /// Rounds of solve and estimate at most.
  int max_rounds = 4;
  /// A round whose factors are all within this (relative) of 1 ends it:
  /// 1 % of a sigma, a tenth of the std of a factor from a flight of a
  /// few thousand sightings.
  double converged_change = 0.01;
};

struct NoiseEstimation {
  /// The factors relative to the noise given (the rounds' products), with
  /// the last round's std (scaled to them) and what it determined.
  NoiseComponents components;
  /// The noise given with the factors applied (sigmas and correlation
  /// times): the noise of the final solve.
  SightingNoise noise;
  int rounds = 0;
  bool converged = false;
  /// Why the estimate stopped short (a solve or a likelihood that failed):
  /// the final solve then used the last noise that worked; empty otherwise.
  std::string failure;
};

struct CalibrationWithEstimatedNoise {
  CalibrationResult result;
  NoiseEstimation estimate;
  /// `options` with the estimated noise: what the final solve ran with.
  CalibrateOptions options;
};

/// Calibrates `problem` as Calibrate does, with the noise estimated from
/// the flight; the result's warnings say what was estimated and what the
/// flight did not determine. Per-row sigmas (CalibrationProblem::row_sigma)
/// are scaled by their group's factor as the noise file's are.
CalibrationWithEstimatedNoise CalibrateEstimatingNoise(const CalibrationProblem& problem,
                                                       const CalibrateOptions& options,
                                                       const NoiseEstimationOptions& estimation = {});

/// The estimate in a line per group ("gimbal: sigma x 2.03 +/- 0.05"), as
/// the warnings and the console give it.
std::string DescribeNoiseEstimate(const NoiseEstimation& estimate);

}  // namespace eocal::calib
