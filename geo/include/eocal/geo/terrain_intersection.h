// Where a line of sight first meets the terrain (terrain.h): marched from
// the gimbal in steps no longer than half a grid cell across the ground
// (passing over what the surface's bounds say it cannot meet), then
// refined to the crossing.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "eocal/geo/terrain.h"

namespace eocal::geo {

/// Where the line of sight meets the surface.
struct TerrainCrossing {
  double distance_m = 0;           ///< from the line's origin
  Eigen::Vector3d point_in_ecef_m;  ///< origin + distance * direction
  Eigen::Vector3d direction_in_ecef;  ///< the line's unit direction
};

struct TerrainIntersectionOptions {
  /// The farthest a crossing is looked for along the line (m): a line of
  /// sight near the horizon meets the ground, if at all, beyond any range
  /// an EO system geo-locates at.
  double max_distance_m = 200e3;
  /// The crossing's accuracy along the line (m).
  double tolerance_m = 1e-4;
  /// The spacing (m) of the exact points the line's height and grid
  /// coordinates are interpolated between (a cubic through four): their
  /// error is about a micrometre at 4 km, and the crossing is
  /// checked on an exact point and found again on exact points where the
  /// interpolation is off by more than the tolerance there.
  double knot_spacing_m = 4000;
};

/// The first crossing, from `origin_in_ecef_m` along the unit vector
/// `direction_in_ecef`, of the surface `reader` reads (of `terrain`);
/// nothing when the line meets no terrain (it points above it, leaves the
/// grid or meets only no-data first, or starts below the surface).
std::optional<TerrainCrossing> FirstCrossing(const Terrain& terrain, TerrainReader& reader,
                                             const Eigen::Vector3d& origin_in_ecef_m,
                                             const Eigen::Vector3d& direction_in_ecef,
                                             const TerrainIntersectionOptions& options = {});

/// The surface's unit normal (east-north-up at the point) at the geodetic
/// point, from its heights a metre either side east and north: for the
/// intersection's uncertainty (calib's terrain_uncertainty.h), computed
/// only where one is asked for.
Eigen::Vector3d SurfaceNormalEnu(TerrainReader& reader, double lat_deg, double lon_deg);

}  // namespace eocal::geo
