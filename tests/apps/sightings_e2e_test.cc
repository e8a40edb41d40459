// eocal sightings end to end: a trajectory and events in, a measurements
// file that the other commands read out; bad input is exit 2 in one line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <numbers>
#include <string>

#include "eocal/io/csv_reader.h"
#include "eocal/io/number.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::RunEocal;
using testing::TempDir;

// 20 s at 50 Hz of a level flight heading 80 deg at 60 m/s, with a gap of
// the POS's between 10 and 10.4 s.
std::string Trajectory() {
  std::string text = "time_s,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg\n";
  for (int k = 0; k <= 1000; ++k) {
    const double t = k / 50.0;
    if (t > 10 && t < 10.4) continue;
    const double north = 60 * std::cos(80 * std::numbers::pi / 180) * t, east = 60 * std::sin(80 * std::numbers::pi / 180) * t;
    for (const double v : {t, 44.95 + north / 111132.0, 124.58 + east / 78847.0, 3000.0, 1.0, 2.0}) {
      io::AppendDouble(v, text);
      text.push_back(',');
    }
    text += "80\n";
  }
  return text;
}

TEST(SightingsEndToEnd, JoinsEventsIntoAMeasurementsFileThatGeolocateReads) {
  TempDir dir;
  const std::string trajectory = dir.Write("t.csv", Trajectory());
  const std::string events = dir.Write(
      "e.csv", "time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m,target_id\n2.51,85,38,4800,A\n15,90,40,5000,A\n");
  const auto r = RunEocal({"sightings", "--trajectory", trajectory, "--events", events, "-o", dir / "m.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("joined 2 of 2 events with 982 trajectory records (CSV)"));
  io::CsvReader m(dir / "m.csv");
  ASSERT_TRUE(m.Next());
  EXPECT_EQ(m.field(0), "2.51");
  EXPECT_NEAR(m.Number(m.RequireColumn("yaw_deg")), 80, 1e-9);
  // The trajectory's metres per degree are round figures (0.2 % off the
  // ellipsoid's at 45 deg), so is the speed it implies.
  EXPECT_NEAR(m.Number(m.RequireColumn("vel_east_mps")), 60 * std::sin(80 * std::numbers::pi / 180), 0.3);
  const auto g = RunEocal({"geolocate", "--measurements", dir / "m.csv", "-o", dir / "targets.csv"});
  EXPECT_THAT(g, testing::Succeeded());
  // Events out of time order: their rows keep it (every command reads a
  // file in any order), and the summary says so.
  const std::string unsorted = dir.Write(
      "u.csv", "time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n15,90,40,5000\n2.51,85,38,4800\n");
  const auto u = RunEocal({"sightings", "--trajectory", trajectory, "--events", unsorted, "-o", dir / "u_m.csv"});
  ASSERT_THAT(u, testing::Succeeded());
  EXPECT_THAT(u.out, HasSubstr("the events are not in time order (" + unsorted +
                               ":3 is earlier than the line above); the rows keep the events' order"));
  EXPECT_EQ(u.err, "");
  EXPECT_THAT(RunEocal({"geolocate", "--measurements", dir / "u_m.csv", "-o", dir / "u_t.csv"}), testing::Succeeded());
  // --sort writes them in time order.
  const auto sorted =
      RunEocal({"sightings", "--trajectory", trajectory, "--events", unsorted, "-o", dir / "s_m.csv", "--sort"});
  ASSERT_THAT(sorted, testing::Succeeded());
  EXPECT_THAT(sorted.out, HasSubstr("--sort wrote the rows in time order"));
  EXPECT_EQ(sorted.err, "");
  io::CsvReader s_m(dir / "s_m.csv");
  ASSERT_TRUE(s_m.Next());
  EXPECT_EQ(s_m.field(0), "2.51");
  EXPECT_THAT(RunEocal({"geolocate", "--measurements", dir / "s_m.csv", "-o", dir / "s_t.csv"}), testing::Succeeded());
}

TEST(SightingsEndToEnd, AnEventInAGapIsExitTwoInOneLineOrWithSkipGapsAWarning) {
  TempDir dir;
  const std::string trajectory = dir.Write("t.csv", Trajectory());
  const std::string events =
      dir.Write("e.csv", "time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n3,90,40,5000\n10.2,90,40,5000\n");
  const auto bad = RunEocal({"sightings", "--trajectory", trajectory, "--events", events, "-o", dir / "m.csv"});
  EXPECT_THAT(bad, testing::RefusedAsBadInput(events + ":3: event at 10.2 s falls in a 0.4 s gap"));
  EXPECT_FALSE(std::filesystem::exists(dir / "m.csv"));
  const auto skip =
      RunEocal({"sightings", "--trajectory", trajectory, "--events", events, "-o", dir / "m.csv", "--skip-gaps"});
  EXPECT_THAT(skip, testing::Succeeded());
  EXPECT_THAT(skip.out, HasSubstr("joined 1 of 2 events"));
  EXPECT_THAT(skip.err, HasSubstr("warning: 1 events fall in trajectory gaps longer than 0.1 s, before its first record or after its last, and were left out "
                                  "(--skip-gaps); lines of " + events + ": 3"));
  const auto format = RunEocal({"sightings", "--trajectory", trajectory, "--events", events, "-o", dir / "x.csv",
                                "--trajectory-format", "xyz"});
  EXPECT_THAT(format, testing::RefusedAsBadInput("--trajectory-format 'xyz': must be csv, sbet or detect"));
}

// Case 6 of the verdicts: --skip-gaps said it skipped gaps, and refused an
// event after the trajectory's end all the same (the edge of a log, where
// an offset clock or a late stop puts the last events).
TEST(SightingsEndToEnd, SkipGapsAlsoLeavesOutEventsBeforeTheFirstRecordAndAfterTheLast) {
  TempDir dir;
  const std::string trajectory = dir.Write("t.csv", Trajectory());  // 0 to 20 s
  const std::string events = dir.Write(
      "e.csv", "time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n-1,90,40,5000\n3,90,40,5000\n25,90,40,5000\n");
  const auto bad = RunEocal({"sightings", "--trajectory", trajectory, "--events", events, "-o", dir / "m.csv"});
  EXPECT_THAT(bad, testing::RefusedAsBadInput(events + ":2: event at -1 s is before the trajectory's first record"));
  const auto skip =
      RunEocal({"sightings", "--trajectory", trajectory, "--events", events, "-o", dir / "m.csv", "--skip-gaps"});
  ASSERT_THAT(skip, testing::Succeeded());
  EXPECT_THAT(skip.out, HasSubstr("joined 1 of 3 events"));
  EXPECT_THAT(skip.err, HasSubstr("lines of " + events + ": 2 4\n"));
  io::CsvReader m(dir / "m.csv");
  ASSERT_TRUE(m.Next());
  EXPECT_EQ(m.field(0), "3");
  EXPECT_FALSE(m.Next());
}

}  // namespace
}  // namespace eocal
