#include "eocal/geo/pointing.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "eocal/geo/wgs84.h"

namespace eocal::geo {
namespace {

constexpr double kRad = std::numbers::pi / 180;

TEST(PointAt, ReadingFedBackThroughTheModelHitsTheTarget) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d target = EcefFromGeodetic({44.9523944 * kRad, 124.5809611 * kRad, 155});
  for (int i = 0; i < 200; ++i) {
    Sighting pose;
    pose.lat_rad = (44.95 + 0.05 * u(rng)) * kRad;
    pose.lon_rad = (124.58 + 0.07 * u(rng)) * kRad;
    pose.height_m = 3155 + 500 * u(rng);
    pose.roll_rad = 20 * kRad * u(rng);
    pose.pitch_rad = 5 * kRad * u(rng);
    pose.yaw_rad = 180 * kRad * u(rng);
    SensorVector e;
    for (int k = 0; k < kNumTerms; ++k) e[k] = 3 * kRad * u(rng);
    const Eigen::Vector3d lever(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    const SensorModel m = SensorModelFrom(e);
    const Eigen::Vector3d platform = EcefFromGeodetic({pose.lat_rad, pose.lon_rad, pose.height_m});

    const GimbalReading<double> r = PointAt(pose, platform, target, m, lever);
    EXPECT_GE(r.gimbal_pitch_rad, 0.0);
    EXPECT_LE(r.gimbal_pitch_rad, std::numbers::pi);
    Sighting s = pose;
    s.gimbal_azimuth_rad = r.gimbal_azimuth_rad;
    s.gimbal_pitch_rad = r.gimbal_pitch_rad;
    s.range_m = r.range_m;
    EXPECT_LT((TargetInEcef(s, platform, m, lever) - target).norm(), 1e-6);
  }
}

TEST(PointAt, StraightDownReadsZeroPitchAndTheHeightAsRange) {
  Sighting pose;
  pose.lat_rad = 30 * kRad;
  pose.lon_rad = 100 * kRad;
  pose.height_m = 2000;
  const Eigen::Vector3d platform = EcefFromGeodetic({pose.lat_rad, pose.lon_rad, 2000});
  const Eigen::Vector3d below = EcefFromGeodetic({pose.lat_rad, pose.lon_rad, 500});
  const GimbalReading<double> r =
      PointAt(pose, platform, below, SensorModel{}, Eigen::Vector3d::Zero().eval());
  EXPECT_NEAR(r.gimbal_pitch_rad, 0.0, 1e-7);
  EXPECT_NEAR(r.range_m, 1500, 1e-6);
}

}  // namespace
}  // namespace eocal::geo
