#include "eocal/calib/targets/terrain_uncertainty.h"

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/terrain_intersection.h"
#include "eocal/geo/units.h"

namespace eocal::calib {

TerrainProjection ProjectionOntoTerrain(const Eigen::Vector3d& direction_enu, const Eigen::Vector3d& normal_enu) {
  const double incidence = normal_enu.dot(direction_enu);  // -sin(grazing angle) for a line going down
  TerrainProjection p;
  p.line_onto_plane = Eigen::Matrix3d::Identity() - direction_enu * normal_enu.transpose() / incidence;
  p.height_effect = direction_enu * (normal_enu.z() / incidence);
  return p;
}

std::optional<TargetUncertainty::Located> LocateOnTerrainWithUncertainty(const TargetUncertainty& uncertainty,
                                                                         const geo::Sighting& s,
                                                                         const geo::Geolocator& geolocator,
                                                                         const geo::Terrain& terrain,
                                                                         geo::TerrainReader& reader,
                                                                         const geo::NoiseVector& row_sigma) {
  const std::optional<geo::TerrainCrossing> crossing = geolocator.LocateOnTerrain(s, terrain, reader);
  if (!crossing) return std::nullopt;
  // The sighting whose laser would have put the target at the crossing:
  // its range terms undone, so the ranged model's Jacobians are those of
  // the point at the crossing's distance.
  const geo::SensorVector& values = uncertainty.values();
  geo::Sighting at_crossing = s;
  at_crossing.range_m = (crossing->distance_m - geo::At(values, geo::Term::kRangeBias)) /
                        (1 + geo::At(values, geo::Term::kRangeScale));
  TargetUncertainty::Located located = uncertainty.LocateWithUncertainty(at_crossing, geolocator, row_sigma);
  located.target_in_ecef_m = crossing->point_in_ecef_m;
  const geo::EnuFrame frame = geo::EnuFrame::AtEcef(located.target_in_ecef_m, located.target);
  const Eigen::Vector3d direction_enu = frame.ecef_from_enu().transpose() * crossing->direction_in_ecef;
  const Eigen::Vector3d normal_enu = geo::SurfaceNormalEnu(reader, located.target.lat_rad * geo::kDegPerRad,
                                                          located.target.lon_rad * geo::kDegPerRad);
  const TerrainProjection p = ProjectionOntoTerrain(direction_enu, normal_enu);
  const double sigma = terrain.height_sigma_m();
  located.covariance.noise = p.line_onto_plane * located.covariance.noise * p.line_onto_plane.transpose() +
                             sigma * sigma * p.height_effect * p.height_effect.transpose();
  located.covariance.calibration =
      p.line_onto_plane * located.covariance.calibration * p.line_onto_plane.transpose();
  return located;
}

std::optional<TerrainSighting> PlaceOnTerrain(const TargetUncertainty& uncertainty, const geo::Sighting& s,
                                              const geo::Geolocator& geolocator, const geo::Terrain& terrain,
                                              geo::TerrainReader& reader) {
  const std::optional<geo::TerrainCrossing> crossing = geolocator.LocateOnTerrain(s, terrain, reader);
  if (!crossing) return std::nullopt;
  const geo::SensorVector& values = uncertainty.values();
  TerrainSighting placed;
  placed.at_crossing = s;
  placed.at_crossing.range_m = (crossing->distance_m - geo::At(values, geo::Term::kRangeBias)) /
                               (1 + geo::At(values, geo::Term::kRangeScale));
  geo::Geodetic point;
  const geo::EnuFrame at = geo::EnuFrame::AtEcef(crossing->point_in_ecef_m, point);
  const Eigen::Vector3d normal_enu =
      geo::SurfaceNormalEnu(reader, point.lat_rad * geo::kDegPerRad, point.lon_rad * geo::kDegPerRad);
  placed.direction_in_ecef = crossing->direction_in_ecef;
  placed.normal_in_ecef = at.ecef_from_enu() * normal_enu;
  placed.normal_up = normal_enu.z();
  placed.height_sigma_m = terrain.height_sigma_m();
  return placed;
}

TargetUncertainty::Jacobians TerrainJacobiansInEnu(const TargetUncertainty& uncertainty, const TerrainSighting& s,
                                                   const geo::EnuFrame& frame, Eigen::Vector3d& height_effect_m,
                                                   const geo::NoiseVector& row_sigma) {
  TargetUncertainty::Jacobians j = uncertainty.JacobiansInEnu(s.at_crossing, frame, row_sigma);
  const Eigen::Matrix3d enu_from_ecef = frame.ecef_from_enu().transpose();
  const Eigen::Vector3d d = enu_from_ecef * s.direction_in_ecef, n = enu_from_ecef * s.normal_in_ecef;
  const double incidence = n.dot(d);
  const Eigen::Matrix3d projection = Eigen::Matrix3d::Identity() - d * n.transpose() / incidence;
  j.noise_scaled = projection * j.noise_scaled;
  j.terms = projection * j.terms;
  height_effect_m = d * (s.normal_up / incidence) * s.height_sigma_m;
  return j;
}

}  // namespace eocal::calib
