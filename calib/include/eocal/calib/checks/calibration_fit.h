// Whether a calibration fits a flight it is applied to: the sightings'
// errors against the control points after correction, each whitened by
// what the calibration predicts for it (the input noise propagated, the
// calibration's own covariance, the point's survey sigma). A calibration
// of another aircraft, or of this one before its sensor was remounted,
// leaves errors far beyond that; so does one applied to the wrong flight.
#pragma once

#include <cstddef>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/calib/targets/target_uncertainty.h"

namespace eocal::calib {

struct CalibrationFitOptions {
  /// The mean chi-square per axis may exceed the calibration's own variance
  /// factor by this much before the calibration "does not fit": 4 is errors
  /// twice what it predicts. Generous on purpose: the sightings of a flight
  /// share their POS's errors in time, so a strict chi-square test on n
  /// sightings as independent ones would refuse sound calibrations.
  double max_ratio = 4;
};

struct CalibrationFit {
  std::size_t n = 0;  ///< ranged sightings of control points tested
  /// sum of r^T C^-1 r over 3 n, r the error after correction (east, north,
  /// up at the point), C what the calibration predicts for it.
  double mean_chi_square = 0;
  double variance_factor = 1;  ///< the calibration's own (what the mean should be near)
  double ratio = 0;            ///< mean_chi_square / variance_factor
  double rms_before_m = 0, rms_after_m = 0;  ///< 3-D RMS
  /// The calibration makes the errors larger than none at all.
  bool worse_than_none = false;
  bool fits = true;
};

/// Tests the calibration `uncertainty` describes (with `geolocator` holding
/// its values) on the sightings `set` of `problem` (their rows' own sigmas
/// where they give them), against its own variance factor.
CalibrationFit TestCalibrationFit(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                                  const TargetUncertainty& uncertainty, const geo::Geolocator& geolocator,
                                  double variance_factor, const CalibrationFitOptions& options = {});

}  // namespace eocal::calib
