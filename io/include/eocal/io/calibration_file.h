// The calibration file (docs/formats.md, calibration), written by
// `calibrate` and read by `geolocate`, `validate`, `report` and `--model`:
//
//   format: eocal-calibration/2
//   method: nonlinear            # or linear
//   status: calibrated           # the verdict (eocal 0.15 on; absent before)
//   parameters_deg: { pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch }   # always
//   std_deg: { same keys }       # 1-sigma; 0 for an angle held fixed
//   terms: { key: value, ... }   # every other term of the model used, in its unit
//   estimated: [ key, ... ]      # the free terms, in the order of `correlation`
//   std: { key: 1-sigma, ... }   # every estimated key, in its unit
//   correlation: N x N list      # order of `estimated`
//   warnings: [ ... ]
//   outliers: [ { line, target_id, residual_m }, ... ]
//
// Format 1 (still read): the five angles only, `correlation` 5 x 5 in the
// order of parameters_deg, and eocal's `lever_arm_m: [x, y, z]` (read as
// lever_arm_x/y/z_m; a file holding both that and lever-arm terms is
// refused). Angles are degrees in the file and radians in CalibrationFile.
// An unknown key in parameters_deg or terms is refused, never half-applied;
// other top-level keys are ignored (later versions add fit statistics).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eocal/geo/sensor_model.h"

namespace eocal::io {

inline constexpr std::string_view kCalibrationKind = "eocal-calibration";
/// The newest format this eocal reads, and the one it writes.
inline constexpr int kCalibrationVersion = 2;

/// The statuses a calibration file's `status` may hold, best first.
inline constexpr std::string_view kCalibrationStatuses[] = {"calibrated", "calibrated with warnings", "model failure",
                                                            "failed"};

/// A sighting that a robust solve set aside.
struct CalibrationOutlier {
  std::size_t line = 0;   ///< line in the measurements file, from 1
  std::string target_id;  ///< the control point it was meant to sight
  double residual_m = 0;  ///< length of its 3-D residual (metres)
};

/// The contents of a calibration file that eocal acts on.
struct CalibrationFile {
  int format = kCalibrationVersion;  ///< the version read (written: always the newest)
  std::string method = "nonlinear";  ///< "linear" or "nonlinear"
  /// The verdict: "calibrated", "calibrated with warnings", "model failure"
  /// or "failed" (kCalibrationStatuses); empty in a file from before verdicts.
  std::string status;
  /// Why (the file's verdict.cause), when the file says.
  std::string status_cause;
  /// Every term of the model (internal units), estimated or held.
  geo::SensorVector values = geo::SensorVector::Zero();
  /// The estimated terms, in the order of `correlation`.
  std::vector<geo::Term> estimated;
  /// Each term's 1-sigma (internal units; 0 for a held term), when known.
  std::optional<geo::SensorVector> std;
  /// Correlation of the estimated terms, when known.
  std::optional<Eigen::MatrixXd> correlation;
  std::vector<std::string> warnings;
  std::vector<CalibrationOutlier> outliers;

  /// The covariance of the estimated terms (internal units^2) in the order
  /// of `estimated`: diag(std) R diag(std), R the file's correlation, or the
  /// identity where it has none (a file's std alone says nothing of how its
  /// terms are correlated); nothing when the file has no std.
  std::optional<Eigen::MatrixXd> Covariance() const;
};

/// Reads a calibration file, format 1 or 2. Throws InputError naming the
/// line and column of a missing key, a wrong type, an unknown format or
/// version, an unknown term, a bad number.
CalibrationFile ReadCalibrationFile(const std::string& path);

/// The YAML text of `calibration` in the newest format; the keys of the map
/// `extra` (if any) follow the standard ones, in their order.
std::string CalibrationYaml(const CalibrationFile& calibration,
                            const YAML::Node& extra = YAML::Node());

/// Writes CalibrationYaml(calibration, extra) to `path` atomically.
void WriteCalibrationFile(const std::string& path, const CalibrationFile& calibration,
                          const YAML::Node& extra = YAML::Node());

}  // namespace eocal::io
