// The control-points file (docs/formats.md): surveyed ground points.
//
// Columns: id, lat_deg, lon_deg, height_m (WGS-84), sigma_m (optional 1-sigma
// survey uncertainty, metres, >= 0). Ids are unique and non-empty.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "eocal/geo/wgs84.h"

namespace eocal::io {

struct ControlPoint {
  std::string id;
  geo::Geodetic position;         ///< surveyed position, radians and metres
  std::optional<double> sigma_m;  ///< 1-sigma survey uncertainty, when given
  std::size_t line = 0;           ///< the row's line in the file, from 1
};

/// Reads a whole control-points file. Throws InputError on bad values, an
/// empty id, or an id used twice (naming both lines).
std::vector<ControlPoint> ReadControlPoints(const std::string& path);

/// Writes `points` as a control-points file, atomically (sigma_m empty where
/// unknown).
void WriteControlPoints(const std::string& path, const std::vector<ControlPoint>& points);

}  // namespace eocal::io
