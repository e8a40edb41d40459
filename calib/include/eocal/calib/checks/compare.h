// Calibration drift: do two calibrations of one platform (independent
// flights) differ by more than their uncertainty? A chi-square over the
// terms both estimated, and what the difference does to a target.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eocal/calib/sensor_config.h"
#include "eocal/geo/sensor_model.h"

namespace eocal::calib {

/// A calibration as compare needs it: every term's value, the estimated
/// terms and their covariance (internal units^2).
struct CalibrationEstimate {
  geo::SensorVector values = geo::SensorVector::Zero();
  ParameterLayout layout;
  Eigen::MatrixXd covariance;
};

struct CompareOptions {
  /// `significant` when the chi-square's p-value is below this.
  double significance = 0.01;
  /// The reference sighting of the target shift: a level platform (roll and
  /// pitch 0) at this slant range (m) and gimbal pitch (deg off nadir), over
  /// every heading and gimbal azimuth on a grid of `grid_deg`.
  double range_m = 5000;
  double gimbal_pitch_deg = 45;
  double grid_deg = 5;
};

/// One term both calibrations estimate (internal units).
struct TermDifference {
  geo::Term term;
  double a = 0, b = 0;
  double std_a = 0, std_b = 0;
  double difference = 0;  ///< b - a
  double std = 0;         ///< sqrt(std_a^2 + std_b^2): the flights are independent
};

struct Comparison {
  std::vector<TermDifference> terms;  ///< in catalogue order
  /// d^T (C_a + C_b)^-1 d over the common terms, with the full covariances.
  double chi2 = 0;
  int dof = 0;
  double p_value = 1;
  bool significant = false;
  /// The largest distance between the targets the two calibrations give
  /// for the reference sighting (m), and the heading and gimbal azimuth
  /// (deg) where it is largest.
  double target_shift_m = 0;
  double at_heading_deg = 0, at_gimbal_azimuth_deg = 0;
};

/// Compares `a` and `b` over the terms both estimate. Throws
/// std::invalid_argument when they share none.
Comparison CompareCalibrations(const CalibrationEstimate& a, const CalibrationEstimate& b,
                               const CompareOptions& options = {});

}  // namespace eocal::calib
