// Stationary targets from many sightings: each target's position by
// weighted least squares over its sightings with the calibration held, and
// how well it is known. The sightings' noise averages down with their
// number; the calibration's error is common to all of them and does not:
// it is added once, as A C A^T (docs/command_line.md).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include <optional>

#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/calib/targets/terrain_uncertainty.h"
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

/// What a target's sightings share beyond the noise file's sigmas: the
/// correlation times of its columns (SightingNoise::correlation_time_s,
/// with each sighting's time) and each row's own sigmas.
struct SightingCorrelation {
  /// Each column's correlation time (s); all zero: independent sightings.
  geo::NoiseVector correlation_time_s = geo::NoiseVector::Zero();
  /// Per sighting, its time (s): needed when a correlation time is given.
  std::vector<double> time_s;
  /// Per sighting, its own sigmas (internal units, NaN where the noise
  /// file's apply), or empty.
  std::vector<geo::NoiseVector> row_sigma;
  bool empty() const { return !(correlation_time_s.array() > 0).any() && row_sigma.empty(); }
};

/// Locates each target: `target_of[i]` (0 .. targets - 1) is sighting i's.
/// The sightings of a target are summed in their order, over `threads`
/// threads by target (the result does not depend on the count).
///
/// With `correlation` not empty, each target's position is the generalised
/// least-squares one over its sightings in time order: the parts of their
/// errors correlated in time (unit Gauss-Markov states, a Kalman filter
/// over the sightings: residuals/innovation_filter.h) are not averaged down
/// as independent ones are, its noise covariance is (A^T V^-1 A)^-1 with V
/// every sighting's error covariance and the cross ones, chi2 the
/// decorrelated residuals', and the calibration's part A C A^T with A the
/// generalised least-squares weights; each row's own sigmas replace the
/// noise's. Without it, today's weighted mean, bit for bit.
///
/// With `terrain` not empty (one per sighting), a sighting placed on the
/// terrain (its entry set; `sightings[i]` its at_crossing) weighs in with
/// its projected covariance (terrain_uncertainty.h), every other as
/// above. Such a target's position is the weighted mean with weights
/// W_i = (N_i + g_i g_i^T + (1 mm)^2 I)^-1 (the floor: a point on the
/// terrain has no error along its normal but the terrain's), its noise
/// covariance the sandwich H^-1 (sum W_i N_i W_i) H^-1, plus the terrain's
/// height error, common to its sightings (they meet the terrain at one
/// point): A_g A_g^T, A_g = H^-1 sum W_i g_i; chi2 over 3 dof per ranged
/// sighting and 2 per placed one, less 3. With correlation times too, the
/// generalised least squares above over the placed sightings' projected
/// Jacobians (the floor on their covariance), the terrain's height error
/// one more state, constant in time, whose effect on a placed sighting is
/// g_i. Per-row sigmas alone (no correlation time) take the weighted mean.
std::vector<LocatedTarget> LocateTargets(const std::vector<geo::Sighting>& sightings,
                                         const std::vector<int>& target_of, int targets,
                                         const geo::Geolocator& geolocator, const TargetUncertainty& uncertainty,
                                         int threads = 1, const SightingCorrelation& correlation = {},
                                         const std::vector<std::optional<TerrainSighting>>& terrain = {});

}  // namespace eocal::calib
