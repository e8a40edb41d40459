// The targets file (`calibrate --targets-out`): the tie targets a bundle
// solved for, one per row.
//
// Columns: id, lat_deg, lon_deg, height_m (WGS-84), std_east_m, std_north_m,
// std_up_m (1-sigma, marginal over the calibration), sightings, outliers.
// Its first four columns are a control-points file's (the reader ignores
// the rest), so a later run can read it with --control-points.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "eocal/geo/wgs84.h"

namespace eocal::io {

struct TargetRow {
  std::string id;
  geo::Geodetic position;  ///< radians and metres
  Eigen::Vector3d std_enu_m = Eigen::Vector3d::Zero();
  std::size_t sightings = 0, outliers = 0;
};

/// Writes `rows` atomically.
void WriteTargets(const std::string& path, const std::vector<TargetRow>& rows);

}  // namespace eocal::io
