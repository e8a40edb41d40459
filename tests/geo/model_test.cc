// The model of docs/geometry.md, checked against geometry a person can
// work out by hand.
#include "eocal/geo/model.h"
#include "eocal/geo/units.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {
namespace {

constexpr double kPositionTolerance_m = 1e-6;

// Level flight heading north at 3155 m over north-east China.
Sighting LevelNorthbound(double gimbal_azimuth_deg, double gimbal_pitch_deg, double range_m) {
  Sighting s;
  s.lat_rad = 44.95 * kRadPerDeg;
  s.lon_rad = 124.58 * kRadPerDeg;
  s.height_m = 3155;
  s.gimbal_azimuth_rad = gimbal_azimuth_deg * kRadPerDeg;
  s.gimbal_pitch_rad = gimbal_pitch_deg * kRadPerDeg;
  s.range_m = range_m;
  return s;
}

Geodetic PlatformOf(const Sighting& s) { return {s.lat_rad, s.lon_rad, s.height_m}; }

// The target's east, north, up (metres) from the platform.
Eigen::Vector3d EnuOffset(const Sighting& s, const SensorVector& terms = SensorVector::Zero()) {
  return EnuFrame(PlatformOf(s)).EnuFromEcef(Geolocator(terms).LocateInEcef(s));
}

SensorVector LeverArm(double x, double y, double z) {
  SensorVector v = SensorVector::Zero();
  At(v, Term::kLeverArmX) = x;
  At(v, Term::kLeverArmY) = y;
  At(v, Term::kLeverArmZ) = z;
  return v;
}

TEST(EcefFromNed, EqualsRzOfLongitudeTimesRyOfMinusLatitudeMinusHalfPi) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lat(-std::numbers::pi / 2, std::numbers::pi / 2);
  std::uniform_real_distribution<double> lon(-std::numbers::pi, 2 * std::numbers::pi);
  for (int i = 0; i < 100; ++i) {
    const double b = lat(rng), l = lon(rng);
    const Matrix3<double> expected = RotZ(l) * RotY(-b - std::numbers::pi / 2);
    EXPECT_TRUE(EcefFromNed(b, l).isApprox(expected, 1e-14)) << "B " << b << " L " << l;
  }
}

TEST(EcefFromNed, AtEquatorAndPrimeMeridianNorthIsZEastIsYDownIsMinusX) {
  const Matrix3<double> m = EcefFromNed(0.0, 0.0);
  EXPECT_TRUE(m.col(0).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(m.col(1).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(m.col(2).isApprox(-Eigen::Vector3d::UnitX()));
}

TEST(ViewAxisInBody, IsThirdColumnOfBodyFromView) {
  for (const double beta : {-2.0, 0.0, 0.7, 3.1}) {
    for (const double alpha : {0.0, 0.4, 1.5707963267948966, 2.5}) {
      EXPECT_TRUE(ViewAxisInBody(beta, alpha).isApprox(BodyFromView(beta, alpha).col(2), 1e-15));
    }
  }
}

TEST(Model, NadirSightingInLevelFlightLandsStraightBelowAtRangeMetresDown) {
  const Sighting s = LevelNorthbound(0, 0, 3000);
  const Geodetic target = Geolocator().Locate(s);
  EXPECT_NEAR(target.lat_rad, s.lat_rad, 1e-12);
  EXPECT_NEAR(target.lon_rad, s.lon_rad, 1e-12);
  EXPECT_NEAR(target.height_m, s.height_m - 3000, kPositionTolerance_m);
}

TEST(Model, ForwardSightingAtZeroYawLandsNorthAtTheSameHeightToFirstOrder) {
  const double range_m = 3000;
  const Sighting s = LevelNorthbound(0, 90, range_m);
  const Geodetic target = Geolocator().Locate(s);
  EXPECT_GT(target.lat_rad, s.lat_rad);
  EXPECT_NEAR(target.lon_rad, s.lon_rad, 1e-12);
  // The level line of sight leaves the curved ellipsoid: the height grows by
  // range^2 / (2 rho), second order, rho >= 6335 km (the smallest radius).
  const double second_order_m = range_m * range_m / (2 * 6335e3);
  EXPECT_GT(target.height_m - s.height_m, 0.0);
  EXPECT_LE(target.height_m - s.height_m, second_order_m);
  const Eigen::Vector3d enu = EnuOffset(s);
  EXPECT_NEAR(enu.x(), 0, kPositionTolerance_m);
  EXPECT_NEAR(enu.y(), range_m, kPositionTolerance_m);
  EXPECT_NEAR(enu.z(), 0, kPositionTolerance_m);
}

TEST(Model, RightAzimuthLooksEastAndRollRightTiltsTheNadirWest) {
  // beta = +90 (right wing) at heading north looks east.
  EXPECT_TRUE(EnuOffset(LevelNorthbound(90, 90, 1000)).isApprox(Eigen::Vector3d(1000, 0, 0), 1e-9));
  // Right wing down by 10 deg: the body's down axis leans west.
  Sighting s = LevelNorthbound(0, 0, 1000);
  s.roll_rad = 10 * kRadPerDeg;
  const Eigen::Vector3d enu = EnuOffset(s);
  EXPECT_NEAR(enu.x(), -1000 * std::sin(10 * kRadPerDeg), kPositionTolerance_m);
  EXPECT_NEAR(enu.y(), 0, kPositionTolerance_m);
}

// Each installation error, for a geometry where its effect is plain: the
// target moves by range * sin(error) in the expected direction.
struct ErrorCase {
  Term parameter;
  double gimbal_pitch_deg;  // 0 = nadir, 90 = forward
  Eigen::Vector3d unit_shift_enu;
};

class InstallationErrorEffect : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(InstallationErrorEffect, MovesTheTargetTheExpectedWay) {
  const ErrorCase c = GetParam();
  constexpr double kRange_m = 3000, kError = 0.5 * kRadPerDeg;
  const Sighting s = LevelNorthbound(0, c.gimbal_pitch_deg, kRange_m);
  SensorVector errors = SensorVector::Zero();
  At(errors, c.parameter) = kError;
  const Eigen::Vector3d shift = EnuOffset(s, errors) - EnuOffset(s);
  const Eigen::Vector3d expected = kRange_m * std::sin(kError) * c.unit_shift_enu;
  // The rest of the shift is second order: range * (1 - cos(error)).
  const double second_order_m = kRange_m * (1 - std::cos(kError)) + kPositionTolerance_m;
  EXPECT_NEAR(shift.x(), expected.x(), second_order_m) << KeyOf(c.parameter);
  EXPECT_NEAR(shift.y(), expected.y(), second_order_m) << KeyOf(c.parameter);
  EXPECT_NEAR(shift.z(), expected.z(), second_order_m) << KeyOf(c.parameter);
}

INSTANTIATE_TEST_SUITE_P(
    FiveErrors, InstallationErrorEffect,
    ::testing::Values(
        // POS yaw turns a forward line of sight to the east (clockwise seen from above).
        ErrorCase{Term::kPosYaw, 90, Eigen::Vector3d(1, 0, 0)},
        // POS pitch tips the nadir forward: north.
        ErrorCase{Term::kPosPitch, 0, Eigen::Vector3d(0, 1, 0)},
        // POS roll rolls the right wing down: the nadir leans west.
        ErrorCase{Term::kPosRoll, 0, Eigen::Vector3d(-1, 0, 0)},
        // Gimbal azimuth turns a forward line of sight to the right: east.
        ErrorCase{Term::kGimbalAzimuth, 90, Eigen::Vector3d(1, 0, 0)},
        // Gimbal pitch tips the nadir toward the nose: north.
        ErrorCase{Term::kGimbalPitch, 0, Eigen::Vector3d(0, 1, 0)}),
    [](const auto& info) { return std::string(KeyOf(info.param.parameter)); });

TEST(Model, YawAndAzimuthErrorsDoNotMoveANadirSighting) {
  const Sighting s = LevelNorthbound(0, 0, 3000);
  for (const Term p : {Term::kPosYaw, Term::kGimbalAzimuth}) {
    SensorVector errors = SensorVector::Zero();
    At(errors, p) = 0.5 * kRadPerDeg;
    EXPECT_LT((EnuOffset(s, errors) - EnuOffset(s)).norm(), kPositionTolerance_m);
  }
}

TEST(Model, LeverArmShiftsTheTargetByTheBodyOffset) {
  // Level, heading north: body x = north, y = east, z = down.
  const Sighting s = LevelNorthbound(0, 0, 3000);
  const Eigen::Vector3d shift = EnuOffset(s, LeverArm(2.0, -1.0, 0.5)) - EnuOffset(s);
  EXPECT_TRUE(shift.isApprox(Eigen::Vector3d(-1.0, 2.0, -0.5), 1e-9)) << shift.transpose();
}

// An oblique sighting in a gentle bank, heading east of north.
Sighting Oblique() {
  Sighting s = LevelNorthbound(37, 55, 4200);
  s.roll_rad = 3 * kRadPerDeg;
  s.pitch_rad = 1 * kRadPerDeg;
  s.yaw_rad = 20 * kRadPerDeg;
  return s;
}

SensorVector One(Term t, double value) {
  SensorVector v = SensorVector::Zero();
  At(v, t) = value;
  return v;
}

TEST(Model, RangeBiasMovesTheTargetAlongTheLineOfSightByTheBias) {
  const Sighting s = Oblique();
  const Eigen::Vector3d before = EnuOffset(s);  // from the gimbal centre: no lever arm
  const Eigen::Vector3d shift = EnuOffset(s, One(Term::kRangeBias, 3.0)) - before;
  EXPECT_LT((shift - 3.0 * before / s.range_m).norm(), kPositionTolerance_m) << shift.transpose();
}

TEST(Model, RangeScaleMovesTheTargetAlongTheLineOfSightByRangeTimesScale) {
  const Sighting s = Oblique();
  const Eigen::Vector3d before = EnuOffset(s);
  const Eigen::Vector3d shift = EnuOffset(s, One(Term::kRangeScale, 250e-6)) - before;
  EXPECT_LT((shift - 250e-6 * before).norm(), kPositionTolerance_m);  // 1.05 m along the line of sight
}

TEST(Model, TimeOffsetMovesTheTargetByVelocityTimesTheOffsetInLevelFlight) {
  Sighting s = Oblique();
  s.roll_rad = s.pitch_rad = 0;
  s.vel_north_mps = 50, s.vel_east_mps = 10, s.vel_down_mps = -1.5;  // no rates: a straight line
  const Eigen::Vector3d shift = EnuOffset(s, One(Term::kTimeOffset, 0.04)) - EnuOffset(s);
  EXPECT_LT((shift - Eigen::Vector3d(0.4, 2.0, 0.06)).norm(), kPositionTolerance_m) << shift.transpose();
}

TEST(Model, TimeOffsetWithAYawRateTurnsTheSightingExactlyAsAYawErrorOfRateTimesOffset) {
  // Rz(d_psi) Rz(psi) = Rz(psi + psi_dot dt): the same rotation, to rounding.
  Sighting s = Oblique();
  s.yaw_rate_rps = 3 * kRadPerDeg;
  EXPECT_LT((EnuOffset(s, One(Term::kTimeOffset, 0.05)) - EnuOffset(s, One(Term::kPosYaw, 0.15 * kRadPerDeg))).norm(),
            kPositionTolerance_m);
}

TEST(Model, AxisTiltHasNoEffectWhenTheLineOfSightIsPerpendicularToTheAzimuthAxis) {
  for (const double azimuth_deg : {-120.0, 0.0, 35.0, 90.0}) {
    const Sighting s = LevelNorthbound(azimuth_deg, 90, 3000);  // horizontal line of sight
    EXPECT_LT((EnuOffset(s, One(Term::kGimbalAxisTilt, 0.5 * kRadPerDeg)) - EnuOffset(s)).norm(), kPositionTolerance_m)
        << "azimuth " << azimuth_deg;
  }
  // Straight down, the tilted pitch axis leans the line of sight to the left
  // (body -y, west when heading north) by range * sin(t).
  const Sighting nadir = LevelNorthbound(0, 0, 3000);
  const Eigen::Vector3d shift = EnuOffset(nadir, One(Term::kGimbalAxisTilt, 0.5 * kRadPerDeg)) - EnuOffset(nadir);
  EXPECT_NEAR(shift.x(), -3000 * std::sin(0.5 * kRadPerDeg), kPositionTolerance_m);
  EXPECT_NEAR(shift.y(), 0, kPositionTolerance_m);
}

TEST(Model, CollimationTurnsAForwardLineOfSightToTheLeft) {
  // alpha = 90 deg: Rx(c) e_z turned forward is [cos c, -sin c, 0]: left of the nose.
  const Sighting s = LevelNorthbound(0, 90, 3000);
  const Eigen::Vector3d shift = EnuOffset(s, One(Term::kGimbalCollimation, 0.5 * kRadPerDeg)) - EnuOffset(s);
  EXPECT_NEAR(shift.x(), -3000 * std::sin(0.5 * kRadPerDeg), kPositionTolerance_m);
  EXPECT_NEAR(shift.y(), 3000 * (std::cos(0.5 * kRadPerDeg) - 1), kPositionTolerance_m);
}

TEST(Model, PitchIndexIsTheGimbalPitchErrorAtZeroAzimuthAndNotAtNinety) {
  // At beta = 0 the encoder's pitch axis is the body's y axis, about which
  // the gimbal pitch installation error turns too; at beta = 90 deg it is
  // the body's x axis.
  const SensorVector index = One(Term::kGimbalPitchIndex, 0.3 * kRadPerDeg);
  const SensorVector mount = One(Term::kGimbalPitch, 0.3 * kRadPerDeg);
  const Sighting ahead = LevelNorthbound(0, 40, 3000);
  EXPECT_LT((EnuOffset(ahead, index) - EnuOffset(ahead, mount)).norm(), kPositionTolerance_m);
  const Sighting abeam = LevelNorthbound(90, 40, 3000);
  EXPECT_GT((EnuOffset(abeam, index) - EnuOffset(abeam, mount)).norm(), 3000 * 0.3 * kRadPerDeg);
}

TEST(Model, MatchesTheContractsChainWrittenOutWithFullMatricesForEveryTerm) {
  // docs/geometry.md, the terms, each matrix from RotX/RotY/RotZ:
  //   T = P + M_gp v dt + M_gp * Rz(dpsi)Ry(dtheta)Rx(dphi) Rz(psi')Ry(theta')Rx(phi') *
  //       (l + Rz(dbeta)Ry(dalpha) Rz(beta)Rx(t)Ry(alpha + i) Rx(c) [0 0 1]^T (rho (1 + s) + b))
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> small(-0.05, 0.05);
  for (int i = 0; i < 50; ++i) {
    Sighting s;
    s.lat_rad = angle(rng) / 2;
    s.lon_rad = angle(rng);
    s.height_m = 5000 * (1 + small(rng));
    s.roll_rad = angle(rng) / 6;
    s.pitch_rad = angle(rng) / 6;
    s.yaw_rad = angle(rng);
    s.gimbal_azimuth_rad = angle(rng);
    s.gimbal_pitch_rad = angle(rng) / 2;
    s.range_m = 4000;
    s.vel_north_mps = 1000 * small(rng), s.vel_east_mps = 1000 * small(rng), s.vel_down_mps = 40 * small(rng);
    s.roll_rate_rps = small(rng), s.pitch_rate_rps = small(rng), s.yaw_rate_rps = small(rng);
    SensorVector e;
    for (int k = 0; k < kNumTerms; ++k) e[k] = small(rng);
    At(e, Term::kRangeBias) *= 100;   // +/- 5 m
    At(e, Term::kRangeScale) *= 1e-2;  // +/- 500 ppm
    At(e, Term::kTimeOffset) *= 2;    // +/- 0.1 s
    const double dt = At(e, Term::kTimeOffset);

    const Eigen::Vector3d p = EcefFromGeodetic(PlatformOf(s));
    const Matrix3<double> m_gp = RotZ(s.lon_rad) * RotY(-s.lat_rad - std::numbers::pi / 2);
    const Matrix3<double> m_pb = RotZ(At(e, Term::kPosYaw)) * RotY(At(e, Term::kPosPitch)) *
                                 RotX(At(e, Term::kPosRoll)) * RotZ(s.yaw_rad + s.yaw_rate_rps * dt) *
                                 RotY(s.pitch_rad + s.pitch_rate_rps * dt) * RotX(s.roll_rad + s.roll_rate_rps * dt);
    const Matrix3<double> m_bv = RotZ(At(e, Term::kGimbalAzimuth)) * RotY(At(e, Term::kGimbalPitch)) *
                                 RotZ(s.gimbal_azimuth_rad) * RotX(At(e, Term::kGimbalAxisTilt)) *
                                 RotY(s.gimbal_pitch_rad + At(e, Term::kGimbalPitchIndex));
    const Eigen::Vector3d u_v = RotX(At(e, Term::kGimbalCollimation)) * Eigen::Vector3d::UnitZ();
    const double rho = s.range_m * (1 + At(e, Term::kRangeScale)) + At(e, Term::kRangeBias);
    const Eigen::Vector3d lever(At(e, Term::kLeverArmX), At(e, Term::kLeverArmY), At(e, Term::kLeverArmZ));
    const Eigen::Vector3d v(s.vel_north_mps, s.vel_east_mps, s.vel_down_mps);
    const Eigen::Vector3d expected = p + m_gp * v * dt + m_gp * m_pb * (lever + m_bv * u_v * rho);
    EXPECT_LT((TargetInEcef(s, p, SensorModelFrom(e)) - expected).norm(), 1e-8);
    EXPECT_LT((Geolocator(e).LocateInEcef(s) - expected).norm(), 1e-8);
    // The imaging frame of the same chain: its origin the gimbal's centre,
    // its axes the full rotation, whose third column is the line of sight.
    const ViewInEcef<double> view = CorrectedViewInEcef(GeometryOf(s, p), SensorModelFrom(e));
    EXPECT_LT((view.origin_m - (p + m_gp * v * dt + m_gp * m_pb * lever)).norm(), 1e-8);
    EXPECT_LT((view.ecef_from_view - m_gp * m_pb * m_bv * RotX(At(e, Term::kGimbalCollimation))).norm(), 1e-12);
    EXPECT_LT((view.origin_m + view.ecef_from_view * Eigen::Vector3d(0, 0, rho) - expected).norm(), 1e-8);
  }
}

}  // namespace
}  // namespace eocal::geo
