// The located-targets file (`eocal locate`, docs/formats.md): one row per
// target_id, its position from all its sightings and how well they fix it.
//
// Columns: target_id, lat_deg, lon_deg, height_m (WGS-84), sigma_east_m,
// sigma_north_m, sigma_up_m (1-sigma in its own east-north-up frame),
// ce90_m, le90_m, sightings; with control points error_east_m,
// error_north_m, error_up_m (target minus control point, empty for an id
// that names none); then chi2, chi2_dof, p_value (whether its sightings
// agree with one point) and calibration_share (the calibration's part of
// the variance).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "eocal/geo/wgs84.h"

namespace eocal::io {

struct LocatedTargetRow {
  std::string id;
  geo::Geodetic position;  ///< radians and metres
  Eigen::Vector3d sigma_enu_m = Eigen::Vector3d::Zero();
  double ce90_m = 0, le90_m = 0;
  std::size_t sightings = 0;
  /// Target minus its control point (m, east-north-up at the point), for
  /// an id that names one.
  std::optional<Eigen::Vector3d> error_enu_m;
  double chi2 = 0;
  std::size_t chi2_dof = 0;
  double p_value = 1;
  double calibration_share = 0;
};

/// Writes `rows` atomically, with the error columns when `with_errors`.
void WriteLocatedTargets(const std::string& path, const std::vector<LocatedTargetRow>& rows, bool with_errors);

}  // namespace eocal::io
