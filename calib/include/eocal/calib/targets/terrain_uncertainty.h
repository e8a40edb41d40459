// The uncertainty of a target placed where a line of sight meets the
// terrain (an angle-only sighting, geo/terrain_intersection.h).
//
// Locally the terrain is its tangent plane n . x = c at the crossing x,
// and x = o + t d with t what makes it so. An error dx_r of the point at a
// fixed distance t (what the ranged model's Jacobians give: the gimbal's
// centre and the line's direction moved by the noise and the calibration)
// and an error dz of the terrain's height (c moves by n_up dz) move the
// crossing by
//   dx = P dx_r + g dz,   P = I - d n^T / (n . d),   g = d n_up / (n . d).
// P removes what is along the line (the range's error, and the range
// terms', which an angle-only sighting does not have: P d = 0) and
// stretches the rest by 1 / sin(grazing angle): at grazing incidence a
// small angular error is a long way on the ground.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/geo/terrain.h"

namespace eocal::calib {

struct TerrainProjection {
  Eigen::Matrix3d line_onto_plane;  ///< P
  Eigen::Vector3d height_effect;    ///< g (m per m of terrain height)
};
/// P and g for the line's unit direction and the terrain's unit normal, both
/// east-north-up.
TerrainProjection ProjectionOntoTerrain(const Eigen::Vector3d& direction_enu, const Eigen::Vector3d& normal_enu);

/// The target of the angle-only sighting `s` where its corrected line of
/// sight first meets `terrain` (read through the calling thread's
/// `reader`), with its covariance in the east-north-up frame at it: the
/// input noise's and the calibration's projected as above, plus the
/// terrain's height sigma (in the noise part: it differs from target to
/// target). `row_sigma`: the row's own sigmas (NaN where the noise's
/// apply). Nothing when the line meets no terrain.
std::optional<TargetUncertainty::Located> LocateOnTerrainWithUncertainty(const TargetUncertainty& uncertainty,
                                                                         const geo::Sighting& s,
                                                                         const geo::Geolocator& geolocator,
                                                                         const geo::Terrain& terrain,
                                                                         geo::TerrainReader& reader,
                                                                         const geo::NoiseVector& row_sigma);

}  // namespace eocal::calib
