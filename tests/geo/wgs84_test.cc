#include "eocal/geo/wgs84.h"
#include "eocal/geo/units.h"

#include <gtest/gtest.h>

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <numbers>

#include "eocal/geo/model.h"

namespace eocal::geo {
namespace {

// GeographicLib's reverse conversion is accurate to a few nanometres.
constexpr double kRoundTripTolerance_m = 1e-8;

TEST(Wgs84, EllipsoidIsExactlyWgs84) {
  EXPECT_EQ(GeographicLib::Constants::WGS84_a(), 6378137.0);
  EXPECT_EQ(GeographicLib::Constants::WGS84_f(), 1 / 298.257223563);
  // On the equator at the prime meridian, ECEF x is the semi-major axis.
  EXPECT_NEAR(EcefFromGeodetic({0, 0, 0}).x(), 6378137.0, 1e-9);
  // At the pole, z is the semi-minor axis b = a (1 - f).
  EXPECT_NEAR(EcefFromGeodetic({90 * kRadPerDeg, 0, 0}).z(), 6378137.0 * (1 - 1 / 298.257223563), 1e-9);
}

TEST(Wgs84, GeodeticEcefRoundTripsAtPolesAntimeridianAndAltitude) {
  const Geodetic cases[] = {
      {90 * kRadPerDeg, 0, 0},                       // north pole
      {-90 * kRadPerDeg, 37 * kRadPerDeg, 1500},           // south pole, arbitrary longitude
      {0, 180 * kRadPerDeg, 0},                      // antimeridian on the equator
      {-33.9 * kRadPerDeg, -179.999999 * kRadPerDeg, 10},  // just west of the antimeridian
      {12.5 * kRadPerDeg, 179.999999 * kRadPerDeg, 10},    // just east of it
      {44.95 * kRadPerDeg, 124.58 * kRadPerDeg, 20000},    // 20 km up
      {89.999 * kRadPerDeg, -45 * kRadPerDeg, 20000},      // near the pole, 20 km up
      {-60 * kRadPerDeg, 300 * kRadPerDeg, -100},          // longitude given in [180, 360)
  };
  for (const Geodetic& g : cases) {
    const Eigen::Vector3d ecef = EcefFromGeodetic(g);
    const Geodetic back = GeodeticFromEcef(ecef);
    // Compare positions, not angles: at a pole longitude is arbitrary.
    EXPECT_LT((EcefFromGeodetic(back) - ecef).norm(), kRoundTripTolerance_m)
        << "lat " << g.lat_rad / kRadPerDeg << " lon " << g.lon_rad / kRadPerDeg << " h " << g.height_m;
    EXPECT_NEAR(back.height_m, g.height_m, kRoundTripTolerance_m);
    EXPECT_NEAR(back.lat_rad, g.lat_rad, 1e-14);
  }
}

TEST(Wgs84, EnuFrameAgreesWithGeographicLibLocalCartesian) {
  const Geodetic origin{44.9523944 * kRadPerDeg, 124.5809611 * kRadPerDeg, 155};
  const EnuFrame frame(origin);
  const GeographicLib::LocalCartesian reference(44.9523944, 124.5809611, 155);
  const Geodetic point{44.99 * kRadPerDeg, 124.51 * kRadPerDeg, 3155};
  double e, n, u;
  reference.Forward(point.lat_rad / kRadPerDeg, point.lon_rad / kRadPerDeg, point.height_m, e, n, u);
  const Eigen::Vector3d enu = frame.EnuFromEcef(EcefFromGeodetic(point));
  EXPECT_NEAR(enu.x(), e, 1e-8);
  EXPECT_NEAR(enu.y(), n, 1e-8);
  EXPECT_NEAR(enu.z(), u, 1e-8);
  EXPECT_LT((frame.EcefFromEnu(enu) - EcefFromGeodetic(point)).norm(), 1e-8);
}

TEST(Wgs84, TheFrameAtAnEcefPointIsTheFrameAtItsGeodeticPosition) {
  for (const Eigen::Vector3d& ecef : {EcefFromGeodetic({0.7845, 2.1744, 155.0}), EcefFromGeodetic({-1.2, -3.1, 9000.0}),
                                      EcefFromGeodetic({1.5707, 0.3, -50.0})}) {
    Geodetic geodetic;
    const EnuFrame frame = EnuFrame::AtEcef(ecef, geodetic);
    const Geodetic expected = GeodeticFromEcef(ecef);
    EXPECT_EQ(geodetic.lat_rad, expected.lat_rad);
    EXPECT_EQ(geodetic.lon_rad, expected.lon_rad);
    EXPECT_EQ(geodetic.height_m, expected.height_m);
    EXPECT_EQ(frame.origin_in_ecef_m(), ecef);
    EXPECT_LT((frame.ecef_from_enu() - EnuFrame(expected).ecef_from_enu()).norm(), 1e-15);
  }
}

TEST(Wgs84, NedAxesOfTheModelAreGeographicLibsEnuAxes) {
  // eq. (5)'s ecef_from_ned must be the ellipsoid's local frame: north =
  // ENU y, east = ENU x, down = -ENU z.
  for (const Geodetic& g :
       {Geodetic{0.3, -2.0, 0}, Geodetic{-1.2, 3.0, 5000}, Geodetic{89.9 * kRadPerDeg, 10 * kRadPerDeg, 0}}) {
    const Eigen::Matrix3d ecef_from_enu = EnuFrame(g).ecef_from_enu();
    const Eigen::Matrix3d ecef_from_ned = EcefFromNed(g.lat_rad, g.lon_rad);
    EXPECT_TRUE(ecef_from_ned.col(0).isApprox(ecef_from_enu.col(1), 1e-14));
    EXPECT_TRUE(ecef_from_ned.col(1).isApprox(ecef_from_enu.col(0), 1e-14));
    EXPECT_TRUE(ecef_from_ned.col(2).isApprox(-ecef_from_enu.col(2), 1e-14));
  }
}

}  // namespace
}  // namespace eocal::geo
