#include "eocal/geo/geolocator.h"

namespace eocal::geo {

Geolocator::Geolocator(const SensorVector& terms) : terms_(terms), model_(SensorModelFrom(terms)) {}

Eigen::Vector3d Geolocator::LocateInEcef(const Sighting& s) const {
  const Eigen::Vector3d platform = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  return TargetInEcef(s, platform, model_);
}

Geodetic Geolocator::Locate(const Sighting& s) const { return GeodeticFromEcef(LocateInEcef(s)); }

}  // namespace eocal::geo
