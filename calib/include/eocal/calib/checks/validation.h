// The statistics of the paper's tables 2 and 6: how far the geo-located
// targets fall from the control points, before and after correction.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/geo/sensor_model.h"

namespace eocal::calib {

struct AxisStatistics {
  double lon_deg = 0;  ///< longitude error (target - control point), degrees
  double lat_deg = 0;  ///< latitude error, degrees
  double alt_m = 0;    ///< difference of ellipsoidal heights, metres
};

struct ValidationStatistics {
  std::size_t n = 0;  ///< sightings used
  /// Root-mean-square of the 3-D error (metres), the 3-D error being the
  /// target minus the control point in the point's east-north-up frame.
  double rms_m = 0;
  /// Length of the mean 3-D error vector (metres).
  double mean_m = 0;
  AxisStatistics sigma;  ///< population standard deviations
  AxisStatistics mean;
  /// The same in metres along east, north and up at each control point:
  /// what a user reads (the degrees above are the paper's tables' units).
  Eigen::Vector3d sigma_enu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_enu_m = Eigen::Vector3d::Zero();
  /// RMS of the horizontal error (east and north, metres).
  double horizontal_rms_m = 0;
};

/// The statistics over the ranged sightings among `observations` (indices
/// into problem.observations: what geo-locates a target by itself)
/// geo-located with the sensor terms `terms` (zero: before correction), over
/// `threads` threads (the statistics do not depend on how many).
ValidationStatistics Validate(const CalibrationProblem& problem,
                              const std::vector<std::size_t>& observations,
                              const geo::SensorVector& terms, int threads = 1);

}  // namespace eocal::calib
