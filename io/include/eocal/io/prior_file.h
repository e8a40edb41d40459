// What is known of the sensor's terms before a flight (docs/command_line.md, calibrate):
// a lab calibration as a prior file, or an earlier calibration file.
//
//   format: eocal-prior/1
//   mean: { key: value, ... }         # any terms of docs/geometry.md, the terms, in their units
//   std: { key: 1-sigma, ... }        # every key of `mean`, > 0
//   correlation: [[...], ...]         # optional, in the order of `mean`
//
// `calibrate --model FILE` takes every term's value from such a file, a
// calibration file or a simulation truth (ReadModelValues).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eocal/geo/sensor_model.h"

namespace eocal::io {

inline constexpr std::string_view kPriorFormat = "eocal-prior/1";

struct PriorFile {
  std::vector<geo::Term> keys;  ///< the keys of `mean`, in the file's order
  geo::SensorVector mean = geo::SensorVector::Zero();  ///< internal units; 0 for a key not given
  geo::SensorVector std = geo::SensorVector::Zero();   ///< internal units; 0 for a key not given
  std::optional<Eigen::MatrixXd> correlation;          ///< over `keys`, when given
};

/// Reads a prior file. Throws InputError naming the line and column of an
/// unknown key, a key of `mean` without a `std` (or the reverse), a std <= 0,
/// a correlation of the wrong size or not a correlation (|r| > 1, a diagonal
/// other than 1, not symmetric).
PriorFile ReadPriorFile(const std::string& path);

/// The prior `calibrate --prior FILE` takes: an eocal-prior/1 file as read,
/// or a calibration file's estimate (its `estimated` keys, their values,
/// std and correlation; a correlation of identity when the file has none).
/// Throws InputError for any other file, or a calibration without std.
PriorFile ReadPriorOrCalibration(const std::string& path);

/// Every term's value (internal units) from a calibration file (format 1 or
/// 2), a prior file (its means; other terms 0) or a simulation truth, by its
/// `format`. Throws InputError for any other file, as each reader does.
geo::SensorVector ReadModelValues(const std::string& path);

}  // namespace eocal::io
