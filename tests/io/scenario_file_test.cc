#include "eocal/io/scenario_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eocal/geo/units.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"
#include "testing/examples.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

const std::string kExamples = eocal::testing::ExamplePath("");

TEST(ScenarioFile, ReadsThePaperFlight) {
  const geo::Scenario s = ReadScenarioFile(kExamples + "paper_flight.yaml");
  EXPECT_EQ(s.name, "paper_flight");
  ASSERT_EQ(s.control_points.size(), 4u);
  EXPECT_EQ(s.control_points[2].id, "P3");
  EXPECT_DOUBLE_EQ(s.control_points[2].position.lat_rad, 44.9523944 * geo::kRadPerDeg);
  EXPECT_DOUBLE_EQ(geo::At(s.truth, geo::Term::kPosYaw), 0.206 * geo::kRadPerDeg);
  ASSERT_EQ(s.segments.size(), 8u);
  EXPECT_EQ(s.segments[0].route, "L1");
  EXPECT_FALSE(s.segments[0].validate);
  EXPECT_TRUE(s.segments[3].validate);
  EXPECT_EQ(s.segments[1].direction, geo::Segment::Direction::kBackward);
  EXPECT_EQ(s.segments[0].spacing.count, 87);
  EXPECT_DOUBLE_EQ(s.segments[0].attitude.roll.sigma_rad, 1.0 * geo::kRadPerDeg);
  EXPECT_DOUBLE_EQ(s.gimbal_limits.pitch_max_rad, 110 * geo::kRadPerDeg);
}

TEST(ScenarioFile, ReadsTieTargetsAfterTheControlPointsAndLetsSegmentsSightThem) {
  const geo::Scenario s = ReadScenarioFile(kExamples + "tie_targets.yaml");
  ASSERT_EQ(s.control_points.size(), 14u);
  EXPECT_FALSE(s.control_points[0].tie);
  for (std::size_t k = 1; k < s.control_points.size(); ++k) EXPECT_TRUE(s.control_points[k].tie) << k;
  EXPECT_EQ(s.control_points[1].id, "T01");
  EXPECT_EQ(s.segments[2].target, "T01");
}

TEST(ScenarioFile, ReadsThePaperSimulationWithOrbits) {
  const geo::Scenario s = ReadScenarioFile(kExamples + "paper_simulation.yaml");
  int orbits = 0;
  for (const geo::Segment& seg : s.segments) orbits += seg.kind == geo::Segment::Kind::kOrbit;
  EXPECT_EQ(orbits, 4);
  EXPECT_FALSE(s.segments[5].clockwise);
  EXPECT_DOUBLE_EQ(s.segments[5].radius_m, 4000);
}

const std::string kHead =
    "format: eocal-scenario/1\n"
    "truth_deg: {pos_yaw: 0, pos_pitch: 0, pos_roll: 0, gimbal_azimuth: 0, gimbal_pitch: 0}\n"
    "control_points:\n"
    "  - {id: P1, lat_deg: 45, lon_deg: 125, height_m: 100}\n"
    "segments:\n";

struct Bad {
  const char* name;
  std::string segments;
  std::string expected;
};

class ScenarioFileBad : public ::testing::TestWithParam<Bad> {};

TEST_P(ScenarioFileBad, IsRefusedNamingLineAndColumn) {
  TempDir dir;
  const std::string p = dir.Write("s.yaml", kHead + GetParam().segments);
  EXPECT_EQ(InputErrorOf([&] { ReadScenarioFile(p); }), p + GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(
    EveryRule, ScenarioFileBad,
    ::testing::Values(
        Bad{"UnknownTarget",
            "  - {route: L1, use: solve, target: P9, height_m: 3000, count: 5,\n"
            "     line: {from: [45, 124.9], to: [45, 125.1]}}\n",
            ":6:37: key 'target' value 'P9': no control point or tie target with this id"},
        Bad{"ATieTargetWithASurveySigma",
            "  - {route: L1, use: solve, target: T1, height_m: 3000, count: 5,\n"
            "     line: {from: [45, 124.9], to: [45, 125.1]}}\n"
            "tie_targets:\n"
            "  - {id: T1, lat_deg: 45, lon_deg: 125, height_m: 100, sigma_m: 1}\n",
            ":9:65: key 'sigma_m': a tie target is not surveyed (make it a control point)"},
        Bad{"ATieTargetWithAControlPointsId",
            "  - {route: L1, use: solve, target: P1, height_m: 3000, count: 5,\n"
            "     line: {from: [45, 124.9], to: [45, 125.1]}}\n"
            "tie_targets:\n"
            "  - {id: P1, lat_deg: 45, lon_deg: 125, height_m: 100}\n",
            ":9:10: key 'id' value 'P1': duplicate id"},
        Bad{"BadUse",
            "  - {route: L1, use: both, target: P1, height_m: 3000, count: 5,\n"
            "     line: {from: [45, 124.9], to: [45, 125.1]}}\n",
            ":6:22: key 'use' value 'both': expected 'solve' or 'validate'"},
        Bad{"NoSpacing",
            "  - {route: L1, use: solve, target: P1, height_m: 3000,\n"
            "     line: {from: [45, 124.9], to: [45, 125.1]}}\n",
            ":6:5: a segment needs exactly one of 'count', 'every_m' and 'every_s'"},
        Bad{"LineAndOrbit",
            "  - {route: L1, use: solve, target: P1, height_m: 3000, count: 5,\n"
            "     line: {from: [45, 124.9], to: [45, 125.1]}, orbit: {centre: [45, 125], radius_m: 1}}\n",
            ":6:5: a segment needs exactly one of 'line' and 'orbit'"},
        Bad{"LatitudeOutOfRange",
            "  - {route: L1, use: solve, target: P1, height_m: 3000, count: 5,\n"
            "     line: {from: [95, 124.9], to: [45, 125.1]}}\n",
            ":7:19: key 'line.from': latitude outside [-90, 90] degrees"},
        Bad{"NegativeRadius",
            "  - {route: O1, use: solve, target: P1, height_m: 3000, count: 5,\n"
            "     orbit: {centre: [45, 125], radius_m: -3}}\n",
            ":7:43: key 'orbit.radius_m': must be > 0"},
        Bad{"NoSegments", "  []\n", ":6:3: key 'segments': the flight needs at least one"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ScenarioFile, MissingTruthIsNamed) {
  TempDir dir;
  const std::string p = dir.Write("s.yaml", "format: eocal-scenario/1\nsegments: []\n");
  EXPECT_EQ(InputErrorOf([&] { ReadScenarioFile(p); }), p + ":1:1: missing key 'truth_deg'");
}

}  // namespace
}  // namespace eocal::io
