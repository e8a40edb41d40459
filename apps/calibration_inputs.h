// The calibration problem, read from the user's files.
#pragma once

#include <string>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/geo/sensor_model.h"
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
  std::size_t rows_with_unknown_target = 0;  ///< ignored (--ignore-unknown-targets)
  std::string unknown_targets;               ///< "P7 (12 rows, first line 57), ..."
  std::vector<std::string> points_without_sightings;
  std::size_t tie_targets = 0;  ///< ids that name no control point (with tie_targets)
  std::size_t angle_only = 0;   ///< sightings without a range (an empty range_m): their line of sight only
};

struct CalibrationInputOptions {
  /// Sightings whose target_id names no control point are skipped and
  /// counted instead of refused.
  bool ignore_unknown_targets = false;
  /// Sightings whose target_id names no control point are of tie targets
  /// (calib::Target::tie), one per id, after the control points.
  bool tie_targets = false;
  /// Not empty: what needs the velocity and rate columns (for example
  /// "time_offset_s is estimated"); a file without them is refused.
  std::string motion_required_by;
  /// Not empty: what needs every row's time (for example "the noise file
  /// correlates errors in time"); a file without a time_s column, or a row
  /// without a time, is refused.
  std::string time_required_by;
};

/// Where the sightings come from: a measurements file, or arrays (the
/// Python module). Each row as the file's reader gives it.
class MeasurementRows {
 public:
  virtual ~MeasurementRows() = default;
  /// The name errors cite (the file's path).
  virtual const std::string& name() const = 0;
  /// The next row (false at the end); InputError naming it if it is bad.
  virtual bool Next(io::Measurement& m) = 0;
  virtual bool has_motion() const = 0;
  virtual bool has_time() const = 0;
  virtual bool has_row_sigma() const = 0;
  /// Refuses the rows when they lack the motion columns, saying `why` they are needed.
  virtual void RequireMotion(const std::string& why) = 0;
  /// After the last row: refuses angles that look like radians.
  virtual void CheckAnglesLookLikeDegrees() = 0;
  /// How many rows there will be, judged after `rows_so_far` (0: unknown).
  virtual std::size_t ExpectedRows(std::size_t rows_so_far) const = 0;
};

/// The same from `rows` and `points` (the control points read).
CalibrationInputs CalibrationInputsOf(MeasurementRows& rows, const std::vector<io::ControlPoint>& points,
                                      const std::string& control_points_path,
                                      const CalibrationInputOptions& options = {});

/// Reads the measurements and control points (none when
/// `control_points_path` is empty). Every sighting with a
/// target_id becomes an observation. Refused (InputError): sightings of ids
/// that name no control point (all of them named, with counts and first
/// lines, unless ignore_unknown_targets), and a row that repeats another
/// (every measured value and the target equal: a sighting logged twice
/// would count twice). Sightings without a target_id are counted, not used.
CalibrationInputs ReadCalibrationInputs(const std::string& measurements_path,
                                        const std::string& control_points_path,
                                        const CalibrationInputOptions& options = {});

}  // namespace eocal::apps
