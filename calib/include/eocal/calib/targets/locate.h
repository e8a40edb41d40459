// Stationary targets from many sightings: each target's position by
// weighted least squares over its sightings with the calibration held, and
// how well it is known. The sightings' noise averages down with their
// number; the calibration's error is common to all of them and does not:
// it is added once, as A C A^T (docs/command_line.md).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/sighting.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

/// One target located from its sightings.
struct LocatedTarget {
  geo::Geodetic position;  ///< WGS-84, radians and metres
  /// Covariance (m^2, east-north-up at `position`): the sightings' noise
  /// after averaging, and the calibration's, which no number of sightings
  /// reduces.
  Eigen::Matrix3d noise_covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d calibration_covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d covariance() const { return noise_covariance + calibration_covariance; }
  std::size_t sightings = 0;
  /// Consistency of the sightings with one point: sum of (p_i - x)^T S_i^-1
  /// (p_i - x), chi-square with 3 (n - 1) degrees of freedom when the
  /// target is stationary and the noise model right, and its p-value (1
  /// for a single sighting).
  double chi2 = 0;
  int dof = 0;
  double p_value = 1;
};

/// Locates each target: `target_of[i]` (0 .. targets - 1) is sighting i's.
/// The sightings of a target are summed in their order, over `threads`
/// threads by target (the result does not depend on the count).
std::vector<LocatedTarget> LocateTargets(const std::vector<geo::Sighting>& sightings,
                                         const std::vector<int>& target_of, int targets,
                                         const geo::Geolocator& geolocator, const TargetUncertainty& uncertainty,
                                         int threads = 1);

}  // namespace eocal::calib
