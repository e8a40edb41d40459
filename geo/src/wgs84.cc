#include "eocal/geo/wgs84.h"

#include <GeographicLib/Geocentric.hpp>
#include <vector>

#include "eocal/geo/units.h"

namespace eocal::geo {
namespace {

// GeographicLib's WGS-84 instance, fetched once: two conversions a row in
// geolocate, each otherwise a call into the library for its static.
const GeographicLib::Geocentric& Earth() {
  static const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  return earth;
}

}  // namespace

Eigen::Vector3d EcefFromGeodetic(const Geodetic& g) {
  Eigen::Vector3d ecef;
  Earth().Forward(g.lat_rad * kDegPerRad, g.lon_rad * kDegPerRad, g.height_m, ecef.x(), ecef.y(),
                  ecef.z());
  return ecef;
}

Geodetic GeodeticFromEcef(const Eigen::Vector3d& ecef_m) {
  double lat_deg, lon_deg, h;
  Earth().Reverse(ecef_m.x(), ecef_m.y(), ecef_m.z(), lat_deg, lon_deg, h);
  return {lat_deg * kRadPerDeg, lon_deg * kRadPerDeg, h};
}

EnuFrame::EnuFrame(const Geodetic& origin) {
  // Row-major, ENU -> ECEF. GeographicLib takes a vector; one per thread
  // saves an allocation per frame (a frame per sighting in the hot loops).
  thread_local std::vector<double> rotation(9);
  Earth().Forward(origin.lat_rad * kDegPerRad, origin.lon_rad * kDegPerRad, origin.height_m,
                  origin_in_ecef_m_.x(), origin_in_ecef_m_.y(), origin_in_ecef_m_.z(), rotation);
  ecef_from_enu_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
}

EnuFrame EnuFrame::AtEcef(const Eigen::Vector3d& origin_in_ecef_m, Geodetic& geodetic) {
  thread_local std::vector<double> rotation(9);
  double lat_deg, lon_deg;
  Earth().Reverse(origin_in_ecef_m.x(), origin_in_ecef_m.y(), origin_in_ecef_m.z(), lat_deg,
                  lon_deg, geodetic.height_m, rotation);
  geodetic.lat_rad = lat_deg * kRadPerDeg;
  geodetic.lon_rad = lon_deg * kRadPerDeg;
  EnuFrame frame;
  frame.origin_in_ecef_m_ = origin_in_ecef_m;
  frame.ecef_from_enu_ =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
  return frame;
}

Eigen::Vector3d EnuFrame::EnuFromEcef(const Eigen::Vector3d& ecef_m) const {
  return ecef_from_enu_.transpose() * (ecef_m - origin_in_ecef_m_);
}

Eigen::Vector3d EnuFrame::EcefFromEnu(const Eigen::Vector3d& enu_m) const {
  return origin_in_ecef_m_ + ecef_from_enu_ * enu_m;
}

}  // namespace eocal::geo
