// The calibration problem, read from the user's files.
#pragma once

#include <string>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/io/control_points.h"
#include "eocal/io/measurements.h"

namespace eocal::apps {

/// A calibration problem and where it came from.
struct CalibrationInputs {
  calib::CalibrationProblem problem;
  std::string measurements_path, control_points_path;
  std::size_t measurement_rows = 0;     ///< data rows in the measurements file
  std::size_t control_point_rows = 0;
  std::size_t rows_without_target = 0;  ///< sightings with an empty target_id: not used
};

/// Reads the measurements and control points. Every sighting with a
/// target_id becomes an observation; an id that names no control point is
/// bad input (InputError naming the line, column and id). Sightings without
/// a target_id are counted, not used.
CalibrationInputs ReadCalibrationInputs(const std::string& measurements_path,
                                        const std::string& control_points_path);

}  // namespace eocal::apps
