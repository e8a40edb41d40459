// Tie targets: unsurveyed features that calibrate the sensor through the
// disagreement of their sightings from different geometries. Before the
// bundle solves for them, each is placed from its sightings with the seed
// estimate and checked for the geometry that makes it worth a parameter.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "eocal/calib/problem.h"
#include "eocal/geo/sensor_model.h"

namespace eocal::calib {

struct TieTargetOptions {
  /// Fewest sightings of a tie target in the solve set. One laser-ranged
  /// sighting places a target by itself, so it says nothing about the
  /// calibration: a tie target earns its three parameters only from the
  /// second sighting on.
  std::size_t min_sightings = 2;
  /// At least two of its lines of sight must differ by this many degrees.
  /// What a tie target tells the calibration is how far apart its sightings
  /// put it; an angle error moves a sighting's point across its line of
  /// sight, so two sightings along nearly the same line are moved alike and
  /// their difference carries almost nothing (2 sin(a/2) of the error: 0.35
  /// at 20 deg, 0.09 at 5 deg), while their common part is absorbed by the
  /// target's position.
  double min_angle_deg = 20;
};

/// Where a tie target starts, and whether it is used.
struct TiePlacement {
  int target = -1;            ///< index into CalibrationProblem::targets
  geo::Geodetic position;     ///< the mean of its sightings geo-located with the seed
  std::size_t sightings = 0;  ///< in the solve set
  /// The largest angle found between two of its lines of sight (deg): exact
  /// up to 2048 sightings, beyond that the best of four farthest-point sweeps
  /// (a lower bound, within a factor 2).
  double spread_deg = 0;
  /// Why it is left out of the solve ("seen in 1 sighting", ...); empty
  /// when it is used.
  std::string left_out;
};

/// A tie target as the bundle solved it.
struct TieTarget {
  int target = -1;             ///< index into CalibrationProblem::targets
  geo::Geodetic position;      ///< WGS-84, radians and metres
  /// Covariance of the position (m^2, east-north-up at it), marginal over the
  /// sensor terms: the sightings' noise and the calibration's uncertainty.
  Eigen::Matrix3d covariance_enu_m2 = Eigen::Matrix3d::Zero();
  std::size_t sightings = 0;   ///< in the solve set
  std::size_t outliers = 0;    ///< of them, set aside by the robust solve
};

/// Places every tie target of `problem` (Target::tie) from its
/// sightings among `set` (indices into problem.observations), geo-located
/// with the sensor terms `seed`; in target order. One with fewer than
/// options.min_sightings, or whose lines of sight all lie within
/// options.min_angle_deg of each other, is marked left out.
std::vector<TiePlacement> PlaceTieTargets(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                                          const geo::SensorVector& seed, const TieTargetOptions& options = {});

}  // namespace eocal::calib
