// The calibration file (INTERFACE.md section 2), written by `calibrate` and
// read by `geolocate` and `validate`:
//
//   format: eocal-calibration/1
//   method: nonlinear            # or linear
//   parameters_deg: { pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch }
//   std_deg: { same keys }       # 1-sigma (optional when read)
//   correlation: 5 x 5 list      # order as parameters_deg (optional when read)
//   warnings: [ ... ]
//   outliers: [ { line, target_id, residual_m }, ... ]
//   lever_arm_m: [x, y, z]       # eocal's addition: body frame, metres (optional)
//
// Angles are degrees in the file and radians in CalibrationFile. Keys the
// reader does not know are allowed (later versions add fit statistics).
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

inline constexpr std::string_view kCalibrationFormat = "eocal-calibration/1";

/// A sighting that a robust solve set aside.
struct CalibrationOutlier {
  std::size_t line = 0;   ///< line in the measurements file, from 1
  std::string target_id;  ///< the control point it was meant to sight
  double residual_m = 0;  ///< length of its 3-D residual (metres)
};

/// The contents of a calibration file that eocal acts on.
struct CalibrationFile {
  std::string method = "nonlinear";  ///< "linear" or "nonlinear"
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
  /// Body-frame offset from the POS reference point to the gimbal centre (m).
  Eigen::Vector3d lever_arm_in_body_m = Eigen::Vector3d::Zero();
};

/// Reads a calibration file. Throws InputError naming the line and column of
/// a missing key, a wrong type, an unknown format or version, a bad number.
CalibrationFile ReadCalibrationFile(const std::string& path);

/// The YAML text of `calibration`; the keys of the map `extra` (if any) follow
/// the standard ones, in their order.
std::string CalibrationYaml(const CalibrationFile& calibration,
                            const YAML::Node& extra = YAML::Node());

/// Writes CalibrationYaml(calibration, extra) to `path` atomically.
void WriteCalibrationFile(const std::string& path, const CalibrationFile& calibration,
                          const YAML::Node& extra = YAML::Node());

}  // namespace eocal::io
