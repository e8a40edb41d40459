#include "eocal/geo/geolocator.h"

namespace eocal::geo {

Geolocator::Geolocator(const SensorVector& terms) : terms_(terms), model_(SensorModelFrom(terms)) {}

Eigen::Vector3d Geolocator::LocateInEcef(const Sighting& s) const {
  const Eigen::Vector3d platform = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  return TargetInEcef(s, platform, model_);
}

Geodetic Geolocator::Locate(const Sighting& s) const { return GeodeticFromEcef(LocateInEcef(s)); }

std::optional<TerrainCrossing> Geolocator::LocateOnTerrain(const Sighting& s, const Terrain& terrain,
                                                           TerrainReader& reader) const {
  const Eigen::Vector3d platform = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const ViewInEcef<double> view = CorrectedViewInEcef(GeometryOf(s, platform), model_);
  // The view's third axis is the corrected line of sight: TargetInEcef is
  // origin + range * it (model.h), so the crossing is the target the
  // sighting would have at that range.
  return FirstCrossing(terrain, reader, view.origin_m, view.ecef_from_view.col(2).normalized());
}

}  // namespace eocal::geo
