// A geo-location error in the track frame: what a missing latency looks
// like there (the report's signed-residual chart rests on this).
#include "eocal/calib/targets/track_residual.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "calib/synthetic.h"
#include "eocal/calib/simulate/flight_simulation.h"
#include "eocal/geo/geolocator.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

TEST(InTrackFrame, ResolvesAnEastNorthErrorAlongAndAcrossTheTrack) {
  geo::Sighting s;
  s.vel_north_mps = 0, s.vel_east_mps = 60;  // eastbound
  s.yaw_rad = 10 * kRadPerDeg;               // crabbing: the velocity decides
  const TrackResidual r = InTrackFrame(s, {2, 1, -0.5}, true);
  EXPECT_NEAR(r.along_m, 2, 1e-12);
  EXPECT_NEAR(r.cross_m, -1, 1e-12) << "north of an eastbound track is left";
  EXPECT_EQ(r.up_m, -0.5);
  EXPECT_NEAR(r.track_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(r.speed_mps, 60, 1e-12);
  // Without motion columns the heading is the track.
  const TrackResidual h = InTrackFrame(s, {2, 1, -0.5}, false);
  EXPECT_NEAR(h.along_m, 2 * std::sin(10 * kRadPerDeg) + std::cos(10 * kRadPerDeg), 1e-12);
  EXPECT_EQ(h.speed_mps, 0);
}

TEST(InTrackFrame, AMissingLatencyIsMinusSpeedTimesItAlongTheTrackOnBothHeadings) {
  // A line flown east then west with a 50 ms latency, geo-located with the
  // true terms but the latency: in east-north the error flips with the
  // heading; along the track it is -v dt = -3 m at 60 m/s both ways (the
  // logged state is that far behind the aircraft), to the attitude's share
  // of the lag (the wander's rates over 50 ms: centimetres).
  geo::Scenario s;
  s.control_points = {{"P", {45 * kRadPerDeg, 125 * kRadPerDeg, 100}, 0}};
  s.truth = testing::PaperTable1Errors();
  geo::At(s.truth, geo::Term::kTimeOffset) = 0.05;
  s.speed_mps = 60;
  geo::Segment seg;
  seg.route = std::string("L1");
  seg.target = std::string("P");
  seg.start = {45.018 * kRadPerDeg, 124.9 * kRadPerDeg, 0};
  seg.end = {45.018 * kRadPerDeg, 125.1 * kRadPerDeg, 0};
  seg.height_m = 3100;
  seg.spacing.count = 40;
  seg.direction = geo::Segment::Direction::kBoth;
  s.segments = {seg};
  const SimulatedFlight flight = FlyScenario(s, 3);
  geo::SensorVector without = s.truth;
  geo::At(without, geo::Term::kTimeOffset) = 0;
  const geo::Geolocator geolocator(without);
  const geo::EnuFrame frame(s.control_points[0].position);
  double east[2] = {0, 0}, along[2] = {0, 0};
  int count[2] = {0, 0};
  for (const Observation& o : flight.problem.observations) {
    const Eigen::Vector3d error = frame.EnuFromEcef(geolocator.LocateInEcef(o.sighting));
    const TrackResidual r = InTrackFrame(o.sighting, error, true);
    const int westbound = o.sighting.vel_east_mps < 0;
    east[westbound] += error.x();
    along[westbound] += r.along_m;
    ++count[westbound];
    EXPECT_NEAR(r.along_m, -3.0, 0.1);
    EXPECT_NEAR(r.cross_m, 0, 0.1);
  }
  ASSERT_GT(count[0], 10);
  ASSERT_GT(count[1], 10);
  EXPECT_LT(east[0] / count[0], -2.9) << "eastbound: the target lands west";
  EXPECT_GT(east[1] / count[1], 2.9) << "westbound: east";
}

}  // namespace
}  // namespace eocal::calib
