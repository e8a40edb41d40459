// Interpolating a POS trajectory between its records, against closed-form
// trajectories: the position as a cubic in ECEF, the attitude by slerp, the
// velocity and the Euler rates as derivatives.
#include "eocal/geo/trajectory.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "eocal/geo/model.h"
#include "eocal/geo/sensor_model.h"
#include "eocal/geo/units.h"

namespace eocal::geo {
namespace {

// The true state at a time: position, velocity in a local east-north-up
// frame, and the Euler angles and their rates.
struct Truth {
  Eigen::Vector3d enu_m, enu_velocity_mps;
  Eigen::Vector3d angles_rad, rates_rps;  // roll, pitch, yaw (yaw any value)
};
using TruthAt = std::function<Truth(double)>;

const EnuFrame& Frame() {
  static const EnuFrame frame(Geodetic{44.95 * kRadPerDeg, 124.58 * kRadPerDeg, 3000});
  return frame;
}

PoseRecord RecordOf(const Truth& x, double t) {
  PoseRecord r;
  r.time_s = t;
  r.position = GeodeticFromEcef(Frame().EcefFromEnu(x.enu_m));
  r.roll_rad = x.angles_rad[0];
  r.pitch_rad = x.angles_rad[1];
  r.yaw_rad = std::fmod(x.angles_rad[2] + 20 * std::numbers::pi, 2 * std::numbers::pi);  // as a POS logs it
  return r;
}

// A coordinated 30-degree-bank turn at 70 m/s (radius v^2 / (g tan 30) =
// 865 m, 4.7 deg/s), climbing at 2 m/s, its track through north; the
// attitude rolling in and out (30 deg sin(0.5 t): up to 15 deg/s) and
// pitching (2 deg + 1 deg sin(0.3 t)), the heading the track's.
Truth Turn(double t) {
  const double v = 70, radius = v * v / (9.80665 * std::tan(30 * kRadPerDeg)), omega = v / radius;
  const double track = 330 * kRadPerDeg + omega * t;  // clockwise, through 360
  Truth x;
  x.enu_m = {-radius * std::cos(track), radius * std::sin(track), 2 * t};
  x.enu_velocity_mps = {v * std::sin(track), v * std::cos(track), 2};
  x.angles_rad = {30 * kRadPerDeg * std::sin(0.5 * t), (2 + std::sin(0.3 * t)) * kRadPerDeg, track};
  x.rates_rps = {15 * kRadPerDeg * std::cos(0.5 * t), 0.3 * kRadPerDeg * std::cos(0.3 * t), omega};
  return x;
}

// A straight leg at a heading of 355 deg, speeding up from 50 m/s at 2 m/s^2,
// descending at 3 m/s, wings level, the nose 1 deg up.
Truth StraightAndSpeedingUp(double t) {
  const double heading = 355 * kRadPerDeg, distance = 50 * t + t * t, speed = 50 + 2 * t;
  Truth x;
  x.enu_m = {distance * std::sin(heading), distance * std::cos(heading), -3 * t};
  x.enu_velocity_mps = {speed * std::sin(heading), speed * std::cos(heading), -3};
  x.angles_rad = {0, 1 * kRadPerDeg, heading};
  x.rates_rps = Eigen::Vector3d::Zero();
  return x;
}

// Records every `period_s` over [0, duration_s], each time moved by up to
// `jitter` of a period (POS logs are not perfectly even).
std::vector<PoseRecord> Records(const TruthAt& truth, double period_s, double duration_s, double jitter = 0) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<PoseRecord> records;
  for (int k = 0; k * period_s <= duration_s; ++k) {
    const double t = (k + (k > 0 ? u(rng) : 0)) * period_s;
    records.push_back(RecordOf(truth(t), t));
  }
  return records;
}

// The pose at `t` from the records bracketing it, with their neighbours.
InterpolatedPose At(const std::vector<PoseRecord>& records, double t) {
  std::size_t k = 1;
  while (k + 1 < records.size() && records[k].time_s < t) ++k;
  return InterpolatePose(k >= 2 ? &records[k - 2] : nullptr, records[k - 1], records[k],
                         k + 1 < records.size() ? &records[k + 1] : nullptr, t);
}

struct Errors {
  double position_m = 0, attitude_deg = 0, velocity_mps = 0, rate_dps = 0;
  double linear_position_m = 0;  // of linear interpolation in ECEF, for scale
};

// The largest errors over `n` random times between the first and the last
// record.
Errors ErrorsOf(const TruthAt& truth, const std::vector<PoseRecord>& records, int n = 4000) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(records.front().time_s, records.back().time_s);
  Errors e;
  for (int i = 0; i < n; ++i) {
    const double t = u(rng);
    const Truth x = truth(t);
    const InterpolatedPose p = At(records, t);
    const Eigen::Vector3d true_ecef = Frame().EcefFromEnu(x.enu_m);
    e.position_m = std::max(e.position_m, (EcefFromGeodetic(p.position) - true_ecef).norm());
    const Matrix3<double> r_true = RotZYX(x.angles_rad[2], x.angles_rad[1], x.angles_rad[0]);
    const Matrix3<double> r = RotZYX(p.yaw_rad, p.pitch_rad, p.roll_rad);
    e.attitude_deg = std::max(e.attitude_deg, Eigen::AngleAxisd(r_true.transpose() * r).angle() * kDegPerRad);
    const Geodetic at = GeodeticFromEcef(true_ecef);
    const Eigen::Vector3d true_ned =
        EcefFromNed(at.lat_rad, at.lon_rad).transpose() * (Frame().ecef_from_enu() * x.enu_velocity_mps);
    e.velocity_mps = std::max(e.velocity_mps, (p.vel_ned_mps - true_ned).norm());
    e.rate_dps = std::max(e.rate_dps, (p.euler_rates_rps - x.rates_rps).cwiseAbs().maxCoeff() * kDegPerRad);
    // Linear interpolation between the bracketing records, for comparison.
    std::size_t k = 1;
    while (k + 1 < records.size() && records[k].time_s < t) ++k;
    const double s = (t - records[k - 1].time_s) / (records[k].time_s - records[k - 1].time_s);
    const Eigen::Vector3d linear =
        (1 - s) * EcefFromGeodetic(records[k - 1].position) + s * EcefFromGeodetic(records[k].position);
    e.linear_position_m = std::max(e.linear_position_m, (linear - true_ecef).norm());
  }
  return e;
}

// The bounds below are the (2 cm, 0.001 deg, 0.05 m/s) and, tighter,
// the interpolants' own error at the step h, which a first-order slip (a
// tangent of the wrong weights, say) exceeds by orders of magnitude:
//   position, a cubic with second-order tangents: h^3 |p'''|; in the turn
//     |p'''| = v omega^2 = 0.46 m/s^3, so 5.8e-8 m at 200 Hz (measured
//     5.9e-9 m) and 3.7e-6 m at 50 Hz (measured 2.3e-7 m); with p''' = 0,
//     rounding in the 6.4e6 m ECEF coordinates, 1e-8 m; 1e-7 m is the floor;
//   velocity, its derivative: h^2 |p'''| = 1.2e-5 m/s at 200 Hz (measured
//     2.4e-6);
//   attitude, slerp at a constant rate between records: h^2 / 8 times the
//     angular acceleration (the roll's 7.5 deg/s^2), 2.3e-5 deg at 200 Hz
//     (measured 3.2e-5 with the yaw and roll rates' coupling): < 1e-4 deg;
//   Euler rates, the derivative of a cubic: h^2 |a'''| (the roll's 3.75
//     deg/s^3), 9.4e-5 deg/s at 200 Hz (measured 1.6e-5).
TEST(InterpolatePose, At200HzATurnThroughNorthIsWithinTwoCentimetresAThousandthOfADegreeAndFiveCentimetresPerSecond) {
  // 60 s of the turn, 200 Hz, records 10 % uneven.
  const Errors e = ErrorsOf(Turn, Records(Turn, 0.005, 60, 0.1));
  EXPECT_LT(e.position_m, 0.02);
  EXPECT_LT(e.attitude_deg, 0.001);
  EXPECT_LT(e.velocity_mps, 0.05);
  EXPECT_LT(e.position_m, 1e-7);
  EXPECT_LT(e.velocity_mps, 1.2e-5);
  EXPECT_LT(e.attitude_deg, 1e-4);
  EXPECT_LT(e.rate_dps, 1e-4);
}

TEST(InterpolatePose, At200HzAStraightLegSpeedingUpThroughNorthIsAsClose) {
  const Errors e = ErrorsOf(StraightAndSpeedingUp, Records(StraightAndSpeedingUp, 0.005, 60, 0.1));
  EXPECT_LT(e.position_m, 1e-7);
  EXPECT_LT(e.velocity_mps, 1.2e-5);
  EXPECT_LT(e.attitude_deg, 1e-6);  // constant: rounding only
  EXPECT_LT(e.rate_dps, 1e-6);
}

TEST(InterpolatePose, At50HzInATurnTheCubicBeatsLinearInterpolation) {
  // Measured: the cubic 2.3e-7 m, linear interpolation in ECEF 2.8e-4 m
  // (a h^2 / 8, a = 5.7 m/s^2), 1200 times as far off.
  const Errors e = ErrorsOf(Turn, Records(Turn, 0.02, 60));
  EXPECT_LT(e.position_m, 3.7e-6);
  EXPECT_LT(e.velocity_mps, 0.05);
  EXPECT_LT(e.position_m * 100, e.linear_position_m);
}

TEST(InterpolatePose, TheFirstAndLastIntervalsUseOneSidedTangents) {
  // Three records only: every time is in an end interval.
  const std::vector<PoseRecord> records = Records(Turn, 0.005, 0.01);
  ASSERT_EQ(records.size(), 3u);
  const Errors e = ErrorsOf(Turn, records, 200);
  EXPECT_LT(e.position_m, 0.02);
  EXPECT_LT(e.attitude_deg, 0.001);
  EXPECT_LT(e.velocity_mps, 0.05);
}

// Slerp between records is exact for a rotation at a constant body rate,
// however far apart the records; interpolating the three Euler angles is
// not (their rates are not constant when the body rotates about a tilted
// axis), and at a heading through north it must also unwrap the yaw. Here:
// records 1 s apart, a body rate of (12, 4, 9) deg/s from 25 deg of roll,
// the heading crossing 0/360 deg. The mutation audit of issue 25 found that
// the other tests cannot tell slerp from component-wise Euler interpolation.
TEST(InterpolatePose, AtAConstantBodyRateTheAttitudeIsExactBetweenRecordsASecondApart) {
  const Eigen::Vector3d rate = Eigen::Vector3d(12, 4, 9) * kRadPerDeg;  // body axes
  const Eigen::Matrix3d start = RotZYX(350 * kRadPerDeg, 3 * kRadPerDeg, 25 * kRadPerDeg);
  auto attitude = [&](double t) -> Eigen::Matrix3d {
    return start * Eigen::AngleAxisd(rate.norm() * t, rate.normalized()).toRotationMatrix();
  };
  std::vector<PoseRecord> records;
  for (int k = 0; k <= 6; ++k) {
    PoseRecord r;
    r.time_s = k;
    r.position = GeodeticFromEcef(Frame().EcefFromEnu(Eigen::Vector3d(70.0 * k, 0, 0)));
    const Eigen::Vector3d euler = EulerAnglesOf(attitude(k));
    r.roll_rad = euler[0], r.pitch_rad = euler[1], r.yaw_rad = euler[2];
    records.push_back(r);
  }
  double slerp_error = 0, euler_error = 0;
  for (double t = 0.05; t < 6; t += 0.1) {
    const InterpolatedPose p = At(records, t);
    const Eigen::Matrix3d truth = attitude(t);
    slerp_error = std::max(slerp_error, Eigen::AngleAxisd(truth.transpose() * RotZYX(p.yaw_rad, p.pitch_rad,
                                                                                       p.roll_rad)).angle());
    // What interpolating the angles would give (yaw unwrapped), for scale.
    const std::size_t k = static_cast<std::size_t>(t);
    const double s = t - k;
    Eigen::Vector3d a = EulerAnglesOf(attitude(k)), b = EulerAnglesOf(attitude(k + 1));
    b[2] = a[2] + std::remainder(b[2] - a[2], 2 * std::numbers::pi);
    const Eigen::Vector3d lerp = (1 - s) * a + s * b;
    euler_error = std::max(euler_error, Eigen::AngleAxisd(truth.transpose() * RotZYX(lerp[2], lerp[1], lerp[0])).angle());
  }
  // Rounding of the rotations: 1e-12 rad; the Euler interpolation is off by
  // about h^2 / 8 times the Euler angles' second derivative, 1e-3 deg here.
  EXPECT_LT(slerp_error * kDegPerRad, 1e-7);
  EXPECT_GT(euler_error * kDegPerRad, 1e-3) << "the geometry does not tell the two apart";
}

TEST(EulerAnglesOf, InvertsRotZYXWithYawInZeroToTwoPi) {
  for (const Eigen::Vector3d& a : {Eigen::Vector3d(0.1, -0.2, 3.0), Eigen::Vector3d(-0.5, 0.3, -0.01),
                                   Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 1.4, 6.2)}) {
    const Eigen::Vector3d b = EulerAnglesOf(RotZYX(a[2], a[1], a[0]));
    EXPECT_NEAR(b[0], a[0], 1e-12);
    EXPECT_NEAR(b[1], a[1], 1e-12);
    EXPECT_NEAR(b[2], std::fmod(a[2] + 2 * std::numbers::pi, 2 * std::numbers::pi), 1e-12);
    EXPECT_GE(b[2], 0);
    EXPECT_LT(b[2], 2 * std::numbers::pi);
  }
}

}  // namespace
}  // namespace eocal::geo
