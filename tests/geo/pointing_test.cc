#include "eocal/geo/pointing.h"
#include "eocal/geo/units.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "eocal/geo/wgs84.h"

namespace eocal::geo {
namespace {


// Every term of the catalogue drawn at a size well past real instruments'
// (3 deg angles, 1 deg gimbal terms, 5 m and 500 ppm of range, half a metre
// of lever arm, a tenth of a second of latency).
SensorVector RandomTerms(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  SensorVector e;
  for (const TermInfo& t : kTerms) {
    const double size = t.paper_angle ? 3 * kRadPerDeg
                        : t.unit == "deg" ? 1 * kRadPerDeg
                        : t.term == Term::kRangeBias ? 5.0
                        : t.term == Term::kRangeScale ? 500e-6
                        : t.term == Term::kTimeOffset ? 0.1
                                                      : 0.5;
    At(e, t.term) = size * u(rng);
  }
  return e;
}

TEST(PointAt, ReadingFedBackThroughTheModelHitsTheTargetWithEveryTerm) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d target = EcefFromGeodetic({44.9523944 * kRadPerDeg, 124.5809611 * kRadPerDeg, 155});
  for (int i = 0; i < 400; ++i) {
    Sighting pose;
    pose.lat_rad = (44.95 + 0.05 * u(rng)) * kRadPerDeg;
    pose.lon_rad = (124.58 + 0.07 * u(rng)) * kRadPerDeg;
    pose.height_m = 3155 + 500 * u(rng);
    pose.roll_rad = 20 * kRadPerDeg * u(rng);
    pose.pitch_rad = 5 * kRadPerDeg * u(rng);
    pose.yaw_rad = 180 * kRadPerDeg * u(rng);
    pose.vel_north_mps = 60 * u(rng);
    pose.vel_east_mps = 60 * u(rng);
    pose.vel_down_mps = 3 * u(rng);
    pose.roll_rate_rps = 10 * kRadPerDeg * u(rng);
    pose.pitch_rate_rps = 3 * kRadPerDeg * u(rng);
    pose.yaw_rate_rps = 5 * kRadPerDeg * u(rng);
    // Half the draws with only the five angles: the chain's short path.
    SensorVector e = RandomTerms(rng);
    if (i % 2) {
      for (const TermInfo& t : kTerms) {
        if (!t.paper_angle) At(e, t.term) = 0;
      }
    }
    const SensorModel m = SensorModelFrom(e);
    const Eigen::Vector3d platform = EcefFromGeodetic({pose.lat_rad, pose.lon_rad, pose.height_m});

    const GimbalReading<double> r = PointAt(pose, platform, target, m);
    EXPECT_GE(r.gimbal_pitch_rad + m.pitch_index, -1e-12);
    EXPECT_LE(r.gimbal_pitch_rad + m.pitch_index, std::numbers::pi + 1e-12);
    EXPECT_GT(r.gimbal_azimuth_rad, -std::numbers::pi);
    EXPECT_LE(r.gimbal_azimuth_rad, std::numbers::pi);
    Sighting s = pose;
    s.gimbal_azimuth_rad = r.gimbal_azimuth_rad;
    s.gimbal_pitch_rad = r.gimbal_pitch_rad;
    s.range_m = r.range_m;
    EXPECT_LT((TargetInEcef(s, platform, m) - target).norm(), 1e-6) << "draw " << i;
  }
}

TEST(PointAt, StraightDownReadsZeroPitchAndTheHeightAsRange) {
  Sighting pose;
  pose.lat_rad = 30 * kRadPerDeg;
  pose.lon_rad = 100 * kRadPerDeg;
  pose.height_m = 2000;
  const Eigen::Vector3d platform = EcefFromGeodetic({pose.lat_rad, pose.lon_rad, 2000});
  const Eigen::Vector3d below = EcefFromGeodetic({pose.lat_rad, pose.lon_rad, 500});
  const GimbalReading<double> r = PointAt(pose, platform, below, SensorModel{});
  EXPECT_NEAR(r.gimbal_pitch_rad, 0.0, 1e-7);
  EXPECT_NEAR(r.range_m, 1500, 1e-6);
  // A laser that reads 2 m long and 100 ppm large reports (1500 - 2) / (1 + 1e-4).
  SensorVector laser = SensorVector::Zero();
  At(laser, Term::kRangeBias) = 2.0;
  At(laser, Term::kRangeScale) = 100e-6;
  EXPECT_NEAR(PointAt(pose, platform, below, SensorModelFrom(laser)).range_m, 1498 / 1.0001, 1e-6);
}

}  // namespace
}  // namespace eocal::geo
