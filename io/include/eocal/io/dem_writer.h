// A terrain grid written as a GeoTIFF (simulate's `terrain` block, and the
// tests' terrains), through GDAL, atomically.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace eocal::io {

struct DemGrid {
  int width = 0, height = 0;
  /// GDAL's geotransform: x = t[0] + t[1] col + t[2] row, y = t[3] + t[4]
  /// col + t[5] row, at a pixel's corner (col, row integers), in the CRS's
  /// units.
  std::array<double, 6> crs_from_pixel{};
  /// The CRS as GDAL's SetFromUserInput takes it ("EPSG:4326", a WKT).
  std::string crs = "EPSG:4326";
  /// Heights (m), row by row from the first (top) row; NaN: no terrain,
  /// written as the band's no-data value.
  std::vector<double> heights;
};

/// Writes `grid` to `path` as a GeoTIFF of 64-bit floats, 256 x 256 tiles,
/// unit "m": built in GDAL's memory file system and moved into place
/// atomically (a failure leaves any earlier file). Throws InputError for a
/// CRS GDAL does not know or a grid whose size is not width x height.
void WriteGeoTiff(const std::string& path, const DemGrid& grid);

/// The no-data value WriteGeoTiff writes for NaN heights.
inline constexpr double kDemNoData = -32768;

}  // namespace eocal::io
