// What a calibration is solved from: sightings of surveyed control points.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "eocal/geo/sighting.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

/// A surveyed ground control point.
struct ControlPoint {
  std::string id;
  geo::Geodetic position;  ///< WGS-84, radians and metres
  double sigma_m = 0;      ///< 1-sigma survey uncertainty per axis (m); 0 = exact
};

/// One laser-ranged sighting of a control point.
struct Observation {
  geo::Sighting sighting;
  int control_point = -1;  ///< index into CalibrationProblem::control_points
  std::size_t line = 0;    ///< line in the measurements file, for messages (0 = unknown)
  std::string route;       ///< flight-line label (may be empty)
  double time_s = 0;       ///< time of the sighting, for ordering (0 = unknown)
};

/// The sightings and the points they sight, with the platform's fixed
/// geometry. Every observation's control_point indexes control_points.
struct CalibrationProblem {
  std::vector<ControlPoint> control_points;
  std::vector<Observation> observations;
  /// Body-frame offset from the POS reference point to the gimbal centre (m).
  Eigen::Vector3d lever_arm_in_body_m = Eigen::Vector3d::Zero();
};

}  // namespace eocal::calib
