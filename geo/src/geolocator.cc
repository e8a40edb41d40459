#include "eocal/geo/geolocator.h"

namespace eocal::geo {

Geolocator::Geolocator(const SensorVector& terms, const Eigen::Vector3d& lever_arm_in_body_m)
    : terms_(terms), lever_arm_in_body_m_(lever_arm_in_body_m), model_(SensorModelFrom(terms)) {}

Eigen::Vector3d Geolocator::LocateInEcef(const Sighting& s) const {
  const Eigen::Vector3d platform = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  return TargetInEcef(s, platform, model_, lever_arm_in_body_m_);
}

Geodetic Geolocator::Locate(const Sighting& s) const { return GeodeticFromEcef(LocateInEcef(s)); }

}  // namespace eocal::geo
