// WGS-84 through GeographicLib: geodetic <-> ECEF and local east-north-up.
//
// The ellipsoid is exactly WGS-84 (a = 6378137 m, f = 1/298.257223563),
// GeographicLib::Geocentric::WGS84(). Conversions are GeographicLib's: the
// forward one is exact to rounding, the reverse one accurate to a few
// nanometres anywhere from the Earth's centre outward (Karney, "Geodesy for
// the navigation engineer", and GeographicLib's documentation).
#pragma once

#include <Eigen/Core>

namespace eocal::geo {

/// A point in WGS-84 geodetic coordinates (EPSG:4979).
struct Geodetic {
  double lat_rad = 0;   ///< geodetic latitude, [-pi/2, pi/2]
  double lon_rad = 0;   ///< longitude; any value, (-pi, pi] when returned
  double height_m = 0;  ///< height above the ellipsoid (m)
};

/// ECEF position (metres) of a geodetic point.
Eigen::Vector3d EcefFromGeodetic(const Geodetic& g);

/// Geodetic coordinates of an ECEF position (metres). Longitude is returned
/// in (-pi, pi]; at the poles it is 0.
Geodetic GeodeticFromEcef(const Eigen::Vector3d& ecef_m);

/// The local east-north-up frame at a point: x east, y north, z up along the
/// ellipsoid normal, origin at the point -- the frame of
/// GeographicLib::LocalCartesian, built from the origin and the ENU -> ECEF
/// rotation that GeographicLib::Geocentric returns. A rigid transform: it
/// costs a matrix product, not a geodetic conversion.
class EnuFrame {
 public:
  explicit EnuFrame(const Geodetic& origin);
  /// The frame at an ECEF point, and (in `geodetic`) the point's geodetic
  /// coordinates, from one reverse conversion: GeodeticFromEcef's, which
  /// gives the rotation too.
  static EnuFrame AtEcef(const Eigen::Vector3d& origin_in_ecef_m, Geodetic& geodetic);

  /// East, north, up (metres) of an ECEF position.
  Eigen::Vector3d EnuFromEcef(const Eigen::Vector3d& ecef_m) const;
  /// ECEF position of east, north, up (metres).
  Eigen::Vector3d EcefFromEnu(const Eigen::Vector3d& enu_m) const;

  /// Rotation from east-north-up to ECEF at the origin.
  const Eigen::Matrix3d& ecef_from_enu() const { return ecef_from_enu_; }
  const Eigen::Vector3d& origin_in_ecef_m() const { return origin_in_ecef_m_; }

 private:
  EnuFrame() = default;
  Eigen::Vector3d origin_in_ecef_m_;
  Eigen::Matrix3d ecef_from_enu_;
};

}  // namespace eocal::geo
