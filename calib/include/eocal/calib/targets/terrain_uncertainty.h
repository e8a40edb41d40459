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

/// A sighting without a range placed on the terrain, for combining with
/// others (locate): the sighting whose laser would have put its target at
/// the crossing (its range terms undone), the line's unit direction and the
/// terrain's unit normal at the crossing (ECEF), and the terrain's height
/// sigma (m).
struct TerrainSighting {
  geo::Sighting at_crossing;
  Eigen::Vector3d direction_in_ecef;
  Eigen::Vector3d normal_in_ecef;
  double normal_up = 1;  ///< the normal's component along the local vertical there
  double height_sigma_m = 0;
};
std::optional<TerrainSighting> PlaceOnTerrain(const TargetUncertainty& uncertainty, const geo::Sighting& s,
                                              const geo::Geolocator& geolocator, const geo::Terrain& terrain,
                                              geo::TerrainReader& reader);

/// The Jacobians of the placed target in the east-north-up `frame` (those
/// of at_crossing, projected onto the terrain: P J), and in
/// `height_effect_m` g times the height sigma (m): the target's move for a
/// 1-sigma terrain height error. `row_sigma`: the row's own sigmas (NaN
/// where the noise's apply).
TargetUncertainty::Jacobians TerrainJacobiansInEnu(const TargetUncertainty& uncertainty, const TerrainSighting& s,
                                                   const geo::EnuFrame& frame, Eigen::Vector3d& height_effect_m,
                                                   const geo::NoiseVector& row_sigma);

}  // namespace eocal::calib
