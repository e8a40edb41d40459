#include "eocal/calib/flight_simulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "calib/synthetic.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/units.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

// One point and one east-west line 2 km north of it, 3 km up.
geo::Scenario OneLine(int count) {
  geo::Scenario s;
  s.control_points = {{"P", {45 * kRadPerDeg, 125 * kRadPerDeg, 100}, 0}};
  s.truth = testing::PaperTable1Errors();
  geo::Segment seg;
  seg.route = std::string("L1");  // (not = "L1": GCC 12 warns falsely, -Wrestrict)
  seg.target = std::string("P");
  seg.start = {45.018 * kRadPerDeg, 124.9 * kRadPerDeg, 0};
  seg.end = {45.018 * kRadPerDeg, 125.1 * kRadPerDeg, 0};
  seg.height_m = 3100;
  seg.spacing.count = count;
  s.segments = {seg};
  return s;
}

TEST(FlyScenario, EveryNoiseFreeSightingGeolocatesOntoItsPointWithTheTrueErrors) {
  geo::Scenario s = OneLine(50);
  s.segments[0].attitude.roll.sigma_rad = 2 * kRadPerDeg;
  s.segments[0].attitude.pitch.mean_rad = 1 * kRadPerDeg;
  const SimulatedFlight flight = FlyScenario(s, 7);
  ASSERT_EQ(flight.problem.observations.size(), 50u);
  const geo::Geolocator truth(s.truth), before;
  const geo::EnuFrame frame(s.control_points[0].position);
  for (const Observation& o : flight.problem.observations) {
    EXPECT_LT(frame.EnuFromEcef(truth.LocateInEcef(o.sighting)).norm(), 1e-6);
    EXPECT_GT(frame.EnuFromEcef(before.LocateInEcef(o.sighting)).norm(), 5.0);
    EXPECT_NEAR(o.sighting.height_m, 3100, 1e-6);
  }
  // Eastbound: the reported yaw is the track (90 deg) plus a zero-mean crab.
  EXPECT_NEAR(flight.problem.observations[10].sighting.yaw_rad, 90 * kRadPerDeg, 0.01);
  // Time runs with the distance at the scenario's speed.
  const double dt = flight.problem.observations[1].time_s - flight.problem.observations[0].time_s;
  EXPECT_NEAR(dt * s.speed_mps * 50, 15.76e3, 0.1e3);  // the line is ~15.8 km long
}

TEST(FlyScenario, BothDirectionsFliesTheLineTwiceAndEveryMetreSpacingCounts) {
  geo::Scenario s = OneLine(0);
  s.segments[0].spacing.every_m = 1000;
  s.segments[0].direction = geo::Segment::Direction::kBoth;
  const SimulatedFlight flight = FlyScenario(s, 1);
  EXPECT_EQ(flight.problem.observations.size(), 2u * 15);  // floor(15.76 km / 1 km) each way
  // Westbound on the way back; yaw reported in [0, 360).
  EXPECT_NEAR(flight.problem.observations.back().sighting.yaw_rad, 270 * kRadPerDeg, 0.01);
}

TEST(FlyScenario, AnOrbitBanksAsACoordinatedTurn) {
  geo::Scenario s = OneLine(1);
  geo::Segment& seg = s.segments[0];
  seg.kind = geo::Segment::Kind::kOrbit;
  seg.centre = s.control_points[0].position;
  seg.radius_m = 2000;
  seg.clockwise = false;
  seg.spacing.count = 36;
  const SimulatedFlight flight = FlyScenario(s, 1);
  ASSERT_EQ(flight.problem.observations.size(), 36u);
  const double bank = std::atan(50.0 * 50.0 / (9.80665 * 2000));
  for (const Observation& o : flight.problem.observations) {
    EXPECT_NEAR(o.sighting.roll_rad, -bank, 1e-12);  // left turn: left wing down
  }
}

TEST(FlyScenario, SightingsPastTheGimbalLimitsAreDroppedAndCounted) {
  geo::Scenario s = OneLine(200);
  const SimulatedFlight all = FlyScenario(s, 3);
  std::size_t beyond = 0;
  constexpr double kLimit = 50 * kRadPerDeg;
  for (const Observation& o : all.problem.observations) beyond += o.sighting.gimbal_pitch_rad > kLimit;
  ASSERT_GT(beyond, 0u);
  ASSERT_LT(beyond, 200u);
  s.gimbal_limits.pitch_max_rad = kLimit;
  const SimulatedFlight limited = FlyScenario(s, 3);
  EXPECT_EQ(limited.dropped_by_gimbal_limits, beyond);
  EXPECT_EQ(limited.problem.observations.size(), 200u - beyond);
  for (const Observation& o : limited.problem.observations) {
    EXPECT_LE(o.sighting.gimbal_pitch_rad, kLimit);
  }
}

TEST(AddMeasurementNoise, TheOutlierModelShortensTheStatedFractionOfRangesByTheStatedAmount) {
  geo::Scenario s = OneLine(2000);
  s.outliers = {0.1, 200, 800};
  s.noise.range_m = 0;  // so that the shortfall is seen exactly
  const SimulatedFlight flight = FlyScenario(s, 5);
  std::mt19937_64 rng(6);
  const NoisyFlight noisy = AddMeasurementNoise(flight, s, rng);
  // Binomial(2000, 0.1): mean 200, sd 13.4; 4 sd either way.
  EXPECT_NEAR(static_cast<double>(noisy.outliers.size()), 200.0, 4 * 13.4);
  std::size_t k = 0;
  for (std::size_t i = 0; i < noisy.problem.observations.size(); ++i) {
    const double shortfall = flight.problem.observations[i].sighting.range_m -
                             noisy.problem.observations[i].sighting.range_m;
    const bool listed = k < noisy.outliers.size() && noisy.outliers[k] == i;
    if (listed) {
      EXPECT_GE(shortfall, 200 - 1e-9);
      EXPECT_LE(shortfall, 800 + 1e-9);
      ++k;
    } else {
      EXPECT_NEAR(shortfall, 0, 1e-9);
    }
  }
}

TEST(FlyScenario, TheAttitudesRandomPartHasTheStatedSpread) {
  // A long line, sightings a correlation time apart: the reported roll's
  // sample std is its sigma within sampling error (n = 400: 3.5 % per sd).
  geo::Scenario s = OneLine(400);
  s.segments[0].attitude.roll = {0, 2 * kRadPerDeg, 0.5};
  const SimulatedFlight flight = FlyScenario(s, 11);
  double sum = 0, sq = 0;
  for (const Observation& o : flight.problem.observations) {
    sum += o.sighting.roll_rad;
    sq += o.sighting.roll_rad * o.sighting.roll_rad;
  }
  const double n = 400, sd = std::sqrt(sq / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd / (2 * kRadPerDeg), 1.0, 4 * 0.035);
}

}  // namespace
}  // namespace eocal::calib
