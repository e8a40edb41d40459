#include "eocal/geo/geolocator.h"

namespace eocal::geo {

Geolocator::Geolocator(const InstallationErrors& errors_rad,
                       const Eigen::Vector3d& lever_arm_in_body_m)
    : errors_rad_(errors_rad),
      lever_arm_in_body_m_(lever_arm_in_body_m),
      misalignment_(MisalignmentFrom(errors_rad.data())) {}

Eigen::Vector3d Geolocator::LocateInEcef(const Sighting& s) const {
  const Eigen::Vector3d platform = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  return TargetInEcef(s, platform, misalignment_, lever_arm_in_body_m_);
}

Geodetic Geolocator::Locate(const Sighting& s) const { return GeodeticFromEcef(LocateInEcef(s)); }

}  // namespace eocal::geo
