// `eocal geolocate`: a measurements file in, the same rows with their
// geo-located targets out.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/sighting_noise.h"
#include "eocal/geo/terrain.h"
#include "eocal/io/control_points.h"

namespace eocal::io {

/// The columns geolocation appends, in this order.
inline constexpr const char* kTargetColumns[] = {"target_lat_deg", "target_lon_deg",
                                                 "target_height_m"};

/// Appends a row's kTargetColumns for `target`: ",lat,lon,height" (degrees,
/// degrees, metres; shortest form), formatted in one buffer and appended at
/// once (this runs for every row of the file).
void AppendTargetColumns(const geo::Geodetic& target, std::string& row);

/// The columns appended, after kTargetColumns, when control points are given:
/// the target minus the control point its row names, in metres, in the
/// control point's local east-north-up frame.
inline constexpr const char* kErrorColumns[] = {"error_east_m", "error_north_m", "error_up_m"};

/// The columns `geolocate --uncertainty` appends, right after
/// kTargetColumns: the target's 1-sigma east, north and up (m, in its own
/// east-north-up frame), CE90 and LE90 (m).
inline constexpr const char* kUncertaintyColumns[] = {"sigma_east_m", "sigma_north_m", "sigma_up_m", "ce90_m",
                                                      "le90_m"};
/// The same names when the input has per-row sigma columns (sigma_north_m,
/// sigma_east_m, ...: the POS's own sigmas, in), which the target's
/// sigma_east_m and sigma_north_m would collide with.
inline constexpr const char* kUncertaintyColumnsBesideRowSigmas[] = {"target_sigma_east_m", "target_sigma_north_m",
                                                                     "target_sigma_up_m", "ce90_m", "le90_m"};

/// A row geo-located with its uncertainty: the target (ECEF and geodetic)
/// and its kUncertaintyColumns.
struct LocatedWithUncertainty {
  Eigen::Vector3d target_in_ecef_m;
  geo::Geodetic target;
  std::array<double, 5> columns;
};
/// Geo-locates `s` with the uncertainty columns, in one computation (the
/// caller's: io has no noise model). Its target must be, to the bit, what
/// the GeolocateFile's geolocator gives: the target columns do not depend
/// on --uncertainty. Called from two threads at once: it must be
/// thread-safe.
/// Its second argument is the row's own sigmas (Measurement::row_sigma:
/// internal units, NaN where the row gives none).
using RowUncertainty = std::function<LocatedWithUncertainty(const geo::Sighting& s, const geo::NoiseVector& row_sigma)>;

/// Terrain for the rows without a range (angle-only: an empty range_m),
/// which without it are refused.
struct TerrainGeolocation {
  const geo::Terrain* terrain = nullptr;  ///< null: angle-only rows are bad input
  /// With --uncertainty: an angle-only row's target where its line of
  /// sight meets the terrain, read through the calling thread's `reader`,
  /// with its uncertainty columns; nothing when it meets no terrain. Called
  /// from two threads at once, each with its own reader.
  std::function<std::optional<LocatedWithUncertainty>(const geo::Sighting& s, const geo::NoiseVector& row_sigma,
                                                      geo::TerrainReader& reader)>
      uncertainty;
};

/// Told, now and then, how far a file has been read: bytes done of the
/// file's size (for a progress line; never on an error path).
using FileProgress = std::function<void(std::size_t bytes_done, std::size_t bytes_total)>;

struct GeolocateFileSummary {
  std::size_t rows = 0;  ///< data rows read and written
  /// Rows with an error vector (their target_id names a given control point).
  std::size_t rows_with_control_point = 0;
  /// Rows whose non-empty target_id names no given control point (their error
  /// columns are left empty), and the first such id.
  std::size_t rows_with_unknown_target = 0;
  std::string first_unknown_target;
  /// Angle-only rows geo-located on the terrain, and those whose line of
  /// sight met none (their target columns are empty) with the first one's
  /// line.
  std::size_t rows_on_terrain = 0;
  std::size_t rows_without_crossing = 0;
  std::size_t first_line_without_crossing = 0;
  /// The file has per-row sigma columns (MeasurementReader::has_row_sigma),
  /// which the row uncertainty does not use yet.
  bool has_row_sigma = false;
};

/// Streams `measurements_path` through `geolocator` into `output_path`:
/// every input column, in input order and as written, then target_lat_deg,
/// target_lon_deg, target_height_m (shortest exact decimal form). Row order
/// is the input's; comment and blank lines are not copied. Memory is one row
/// and fixed buffers. The output is written atomically; an output path that
/// names the input is refused. When `control_points` is not empty the
/// kErrorColumns follow, for rows whose target_id names one of them. Throws
/// InputError for bad input, including an input that already has one of the
/// appended columns.
///
/// When `geojson_path` is not empty, the targets are also written there as
/// GeoJSON points with properties row (the line), target_id and route (when
/// the file has them) and error_m (the 3-D error, when a control point is
/// known).
///
/// When `uncertainty` is set, the kUncertaintyColumns follow the target
/// columns (before the error columns), and the GeoJSON points get ce90_m.
///
/// With `terrain`, a row with an empty range_m is placed where its line of
/// sight first meets the terrain (Geolocator::LocateOnTerrain); a row whose
/// line meets none keeps its input columns and gets empty appended ones,
/// and no GeoJSON point. Without it such a row is bad input.
GeolocateFileSummary GeolocateFile(const std::string& measurements_path,
                                   const std::string& output_path,
                                   const geo::Geolocator& geolocator,
                                   const std::vector<ControlPoint>& control_points = {},
                                   const std::string& geojson_path = "",
                                   const RowUncertainty& uncertainty = {},
                                   const FileProgress& progress = {},
                                   const TerrainGeolocation& terrain = {});

}  // namespace eocal::io
