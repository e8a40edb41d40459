#include "eocal/calib/simulate/flight_simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "calib/synthetic.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/trajectory.h"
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
  s.noise[geo::Quantity::kRange] = 0;  // so that the shortfall is seen exactly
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

TEST(AddMeasurementNoise, APointSurveyedWithASigmaIsOffByAFreshDrawOfItEachTime) {
  // The file's point is the truth plus the drawn error (ENU), a point with
  // no sigma is exact, and over 400 draws each axis spreads by sigma
  // (sample std within 4 x 1/sqrt(2 x 400) = 14 %).
  geo::Scenario s = OneLine(10);
  ASSERT_FALSE(s.control_points.empty());
  s.control_points[0].sigma_m = 1.5;
  const SimulatedFlight flight = FlyScenario(s, 5);
  const geo::EnuFrame truth(flight.problem.targets[0].position);
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  constexpr int kDraws = 400;
  for (int d = 0; d < kDraws; ++d) {
    std::mt19937_64 rng(100 + d);
    const NoisyFlight noisy = AddMeasurementNoise(flight, s, rng);
    const Eigen::Vector3d surveyed = truth.EnuFromEcef(geo::EcefFromGeodetic(noisy.problem.targets[0].position));
    EXPECT_LT((surveyed - noisy.survey_errors_enu_m[0]).norm(), 1e-6);
    sq += surveyed.cwiseAbs2() / kDraws;
  }
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(std::sqrt(sq[axis]), 1.5, 0.14 * 1.5) << axis;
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

namespace eocal::calib {
namespace {

// An orbit of the point, banked, with the attitude wandering.
geo::Scenario OneOrbit(double speed_mps) {
  geo::Scenario s = OneLine(0);
  geo::Segment& seg = s.segments[0];
  seg.kind = geo::Segment::Kind::kOrbit;
  seg.centre = {45 * kRadPerDeg, 125 * kRadPerDeg, 0};
  seg.radius_m = 3000;
  seg.spacing.count = 90;
  seg.speed_mps = speed_mps;
  seg.attitude.roll.sigma_rad = seg.attitude.pitch.sigma_rad = seg.attitude.crab.sigma_rad = 1 * kRadPerDeg;
  seg.attitude.roll.correlation_s = seg.attitude.crab.correlation_s = 30;
  return s;
}

TEST(FlyScenario, VelocityAndRatesAreThoseOfTheFlownTrajectory) {
  const SimulatedFlight flight = FlyScenario(OneOrbit(70), 3);
  const auto& obs = flight.problem.observations;
  ASSERT_EQ(obs.size(), 90u);
  EXPECT_TRUE(flight.problem.has_motion);
  const geo::EnuFrame frame({45 * kRadPerDeg, 125 * kRadPerDeg, 0});
  for (std::size_t k = 1; k + 1 < obs.size(); ++k) {
    const geo::Sighting &a = obs[k - 1].sighting, &s = obs[k].sighting, &b = obs[k + 1].sighting;
    const double dt = obs[k + 1].time_s - obs[k - 1].time_s;
    // The segment's own speed, along the circle.
    EXPECT_NEAR(std::hypot(s.vel_north_mps, s.vel_east_mps), 70, 1e-9);
    // Central differences of the positions: the velocity to the chord's
    // sagitta, v (1 - cos(w dt / 2) ... ) ~ 0.3 % at 4 degrees a step.
    const Eigen::Vector3d pa = frame.EnuFromEcef(geo::EcefFromGeodetic({a.lat_rad, a.lon_rad, a.height_m}));
    const Eigen::Vector3d pb = frame.EnuFromEcef(geo::EcefFromGeodetic({b.lat_rad, b.lon_rad, b.height_m}));
    EXPECT_NEAR((pb - pa).x() / dt, s.vel_east_mps, 0.01 * 70);
    EXPECT_NEAR((pb - pa).y() / dt, s.vel_north_mps, 0.01 * 70);
    // The logged angles' rates are their central differences (the smooth
    // attitude passes through the draws with Catmull-Rom tangents); the yaw's
    // includes the turn, 70 / 3000 rad/s.
    EXPECT_NEAR(s.roll_rate_rps, (b.roll_rad - a.roll_rad) / dt, 1e-12);
    const double dyaw = std::remainder(b.yaw_rad - a.yaw_rad, 2 * std::numbers::pi);
    EXPECT_NEAR(s.yaw_rate_rps, dyaw / dt, 1e-9);
    EXPECT_NEAR(s.yaw_rate_rps, 70.0 / 3000, 0.3 * 70.0 / 3000);
  }
}

TEST(FlyScenario, ALatencyIsFlownAsTheStateThatMuchEarlierAndTheModelUndoesItToSecondOrder) {
  // Every term in the truth, 50 ms of latency, the attitude wandering.
  // Geo-located with the true terms (the latency by its first-order form),
  // each noise-free sighting lands on the point to second order in dt:
  // 1/2 a dt^2 of the platform (0 on a line, 2 mm on the orbit's 1.6 m/s^2)
  // and of the attitude, whose wander curves by up to ~0.15 deg/s^2 per
  // angle (1 deg over 30 s, drawn every 3-4 s; 3 sigma of 180 draws): 2e-4
  // deg, 3 cm at 8 km, for each of roll, pitch and crab, 5 cm together at
  // worst; 10 cm allowed. Ignored on a straight line, the latency misplaces
  // the point by about v dt = 3.5 m (on an orbit of the point it nearly
  // cancels: the body turns back toward the point as fast as it moves on).
  for (const bool orbit : {false, true}) {
    geo::Scenario s = OneOrbit(70);
    if (!orbit) {
      s.segments[0].kind = geo::Segment::Kind::kLine;
      s.segments[0].spacing.count = 60;
    }
    s.truth = testing::EveryTermTruth();
    const SimulatedFlight flight = FlyScenario(s, 5);
    const geo::Geolocator truth(s.truth);
    geo::SensorVector no_latency = s.truth;
    geo::At(no_latency, geo::Term::kTimeOffset) = 0;
    const geo::Geolocator ignoring_it(no_latency);
    const geo::EnuFrame frame(s.control_points[0].position);
    for (const Observation& o : flight.problem.observations) {
      EXPECT_LT(frame.EnuFromEcef(truth.LocateInEcef(o.sighting)).norm(), 0.10) << (orbit ? "orbit" : "line");
      if (!orbit) {
        EXPECT_GT(frame.EnuFromEcef(ignoring_it.LocateInEcef(o.sighting)).norm(), 2.0);
      }
    }
  }
}

// An orbit of the point then a line past it, 50 ms of latency: what
// `simulate --raw` flies.
geo::Scenario OrbitThenLine() {
  geo::Scenario s = OneOrbit(70);
  geo::Segment line = OneLine(60).segments[0];
  line.attitude = s.segments[0].attitude;
  line.route = std::string("L2");
  s.segments.push_back(line);
  s.truth = testing::EveryTermTruth();
  return s;
}

TEST(FlyScenario, TheTrajectoryIsTheFlownStateOnAGridOfTimesAroundEachPathAndChangesNoSighting) {
  const geo::Scenario s = OrbitThenLine();
  const SimulatedFlight without = FlyScenario(s, 5);
  FlightOptions options;
  options.trajectory_rate_hz = 50;
  const SimulatedFlight flight = FlyScenario(s, 5, options);
  EXPECT_TRUE(without.trajectory.empty());
  // Asking for the trajectory draws nothing more: the same sightings, bit for bit.
  ASSERT_EQ(flight.problem.observations.size(), without.problem.observations.size());
  for (std::size_t i = 0; i < flight.problem.observations.size(); ++i) {
    EXPECT_EQ(flight.problem.observations[i].sighting.roll_rad, without.problem.observations[i].sighting.roll_rad);
    EXPECT_EQ(flight.problem.observations[i].sighting.range_m, without.problem.observations[i].sighting.range_m);
  }
  // Records every 1/50 s on a grid, strictly forward, with one gap: the turn
  // between the orbit and the line (turn_s, less the two margins).
  const std::vector<geo::PoseRecord>& t = flight.trajectory;
  ASSERT_GT(t.size(), 100u);
  int gaps = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    ASSERT_GT(t[k].time_s, t[k - 1].time_s);
    EXPECT_DOUBLE_EQ(t[k].time_s * 50, std::round(t[k].time_s * 50));
    if (t[k].time_s - t[k - 1].time_s > 0.03) {
      ++gaps;
      EXPECT_NEAR(t[k].time_s - t[k - 1].time_s, s.turn_s - 2 * options.trajectory_margin_s, 0.03);
    }
  }
  EXPECT_EQ(gaps, 1);
  EXPECT_LE(t.front().time_s, -options.trajectory_margin_s + 0.02);
}

TEST(FlyScenario, TheTrajectoryInterpolatedAtEachEventsStampIsTheStateTheSightingLogged) {
  // An event is stamped dt = time_offset_s before its sighting; the POS
  // state there, interpolated from the 50 Hz records as `eocal sightings`
  // does, must be the state the simulator logged for that sighting, to the
  // interpolants' errors at h = 0.02 s:
  // - position: a cubic, h^4 terms: micrometres;
  // - attitude: slerp is linear in the rotation between two records, so each
  //   angle errs by up to h^2 / 8 max|theta''| over the interval (the
  //   coupling of the axes is second order in the small steps, ~1e-9 rad).
  //   theta'' is linear within the interval (the wander is a cubic spline
  //   between draws 3 s apart), so its largest value there is at an end, and
  //   the records' second differences give it: a bound from the flight
  //   itself, up to ~3e-7 rad here (1.5 mm at 5 km);
  // - the angles' rates: the derivative of a cubic through the records,
  //   h^2 terms of the wander's third derivative: 1e-6 rad/s allowed;
  // - velocity: the simulator flies each path in the tangent plane at its
  //   reference point and logs the speed along the plane's track, whose
  //   azimuth is off the local one by the meridians' convergence, up to
  //   (L / R) tan(lat) = 15.8 km / 6371 km at 45 deg = 2.5e-3 rad at the far
  //   end of the line: 0.17 m/s at 70 m/s (9 mm over the 50 ms latency).
  //   The interpolated velocity is the positions' true derivative.
  const geo::Scenario s = OrbitThenLine();
  FlightOptions options;
  options.trajectory_rate_hz = 50;
  const SimulatedFlight flight = FlyScenario(s, 5, options);
  const std::vector<geo::PoseRecord>& t = flight.trajectory;
  const double latency_s = geo::At(s.truth, geo::Term::kTimeOffset);
  ASSERT_EQ(latency_s, 0.05);
  for (const Observation& o : flight.problem.observations) {
    const double stamp = o.time_s - latency_s;
    const auto after = std::upper_bound(t.begin(), t.end(), stamp,
                                        [](double x, const geo::PoseRecord& r) { return x < r.time_s; });
    ASSERT_TRUE(after != t.begin() && after != t.end()) << stamp;
    const std::size_t k = after - t.begin();  // t[k - 1] <= stamp < t[k]
    ASSERT_LT(t[k].time_s - t[k - 1].time_s, 0.03) << "in the turn's gap: " << stamp;
    const geo::InterpolatedPose p = geo::InterpolatePose(k >= 2 ? &t[k - 2] : nullptr, t[k - 1], t[k],
                                                         k + 1 < t.size() ? &t[k + 1] : nullptr, stamp);
    const geo::Sighting& logged = o.sighting;
    const Eigen::Vector3d at = geo::EcefFromGeodetic(p.position);
    EXPECT_LT((at - geo::EcefFromGeodetic({logged.lat_rad, logged.lon_rad, logged.height_m})).norm(), 1e-4);
    ASSERT_TRUE(k >= 2 && k + 1 < t.size());
    auto bound = [&](auto angle) {
      double curvature = 0;  // max |theta''| at t[k - 1] and t[k]
      for (const std::size_t j : {k - 1, k}) {
        const double d2 = std::remainder(angle(t[j + 1]) - 2 * angle(t[j]) + angle(t[j - 1]), 2 * std::numbers::pi);
        curvature = std::max(curvature, std::abs(d2) / (0.02 * 0.02));
      }
      // 10 % more where a knot of the spline falls in the interval: theta''
      // jumps there, and the second differences straddle it.
      return 1.1 * 0.02 * 0.02 / 8 * curvature + 2e-9;
    };
    EXPECT_NEAR(p.roll_rad, logged.roll_rad, bound([](const geo::PoseRecord& r) { return r.roll_rad; }));
    EXPECT_NEAR(p.pitch_rad, logged.pitch_rad, bound([](const geo::PoseRecord& r) { return r.pitch_rad; }));
    EXPECT_NEAR(std::remainder(p.yaw_rad - logged.yaw_rad, 2 * std::numbers::pi), 0,
                bound([](const geo::PoseRecord& r) { return r.yaw_rad; }));
    const double convergence = 70 * (15.8e3 / 6371e3) * std::tan(45 * kRadPerDeg);
    EXPECT_NEAR(p.vel_ned_mps.x(), logged.vel_north_mps, convergence);
    EXPECT_NEAR(p.vel_ned_mps.y(), logged.vel_east_mps, convergence);
    EXPECT_NEAR(p.vel_ned_mps.z(), logged.vel_down_mps, 1e-3);
    EXPECT_NEAR(p.euler_rates_rps.x(), logged.roll_rate_rps, 1e-6);
    EXPECT_NEAR(p.euler_rates_rps.y(), logged.pitch_rate_rps, 1e-6);
    EXPECT_NEAR(p.euler_rates_rps.z(), logged.yaw_rate_rps, 1e-6);
  }
}

}  // namespace
}  // namespace eocal::calib
