// Trajectory and events files: what TrajectoryWriter and WriteEvents write,
// TrajectoryReader and the CSV reader read back as it was; a trajectory's
// format is told from its content.
#include "eocal/io/trajectory_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "eocal/geo/units.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/events_file.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using geo::kRadPerDeg;
using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

// A turn through north (yaw 359.9 deg to 0.2 deg), banked, south of the
// equator and west of Greenwich: every sign and the yaw's wrap.
std::vector<geo::PoseRecord> Records() {
  std::vector<geo::PoseRecord> records;
  for (int k = 0; k < 5000; ++k) {
    const double t = 1000 + k / 200.0;
    records.push_back({t,
                       {-33.9 * kRadPerDeg + 1e-7 * k, -70.6 * kRadPerDeg - 2e-7 * k, 2500 + 0.01 * k},
                       -25 * kRadPerDeg,
                       1.3 * kRadPerDeg,
                       std::fmod((359.9 + 0.3 * k / 5000) * kRadPerDeg, 2 * std::numbers::pi)});
  }
  return records;
}

TEST(TrajectoryWriter, WhatItWritesInEitherFormatReadsBackAsTheRecordsItWasGiven) {
  TempDir dir;
  const std::vector<geo::PoseRecord> records = Records();
  for (const TrajectoryFormat format : {TrajectoryFormat::kCsv, TrajectoryFormat::kSbet}) {
    const bool sbet = format == TrajectoryFormat::kSbet;
    const std::string path = dir / (sbet ? "t.sbet" : "t.csv");
    TrajectoryWriter writer(path, format, {.sbet_wander_rad = sbet ? -0.7 : 0.0});
    for (const geo::PoseRecord& r : records) writer.Append(r);
    writer.Commit();
    EXPECT_EQ(writer.records(), records.size());
    if (sbet) {
      EXPECT_EQ(std::filesystem::file_size(path), records.size() * kSbetRecordBytes);
    }
    // Read back with the format detected from the content.
    TrajectoryReader reader(path);
    EXPECT_EQ(reader.format(), format);
    geo::PoseRecord r;
    for (const geo::PoseRecord& expected : records) {
      ASSERT_TRUE(reader.Next(r));
      // CSV: shortest round-trip degrees, so radians to an ulp of the
      // conversion; SBET: radians as they are, the heading less the wander
      // angle to an ulp of 2 pi.
      EXPECT_EQ(r.time_s, expected.time_s);
      EXPECT_NEAR(r.position.lat_rad, expected.position.lat_rad, 1e-15);
      EXPECT_NEAR(r.position.lon_rad, expected.position.lon_rad, 1e-15);
      EXPECT_EQ(r.position.height_m, expected.position.height_m);
      EXPECT_NEAR(r.roll_rad, expected.roll_rad, 1e-15);
      EXPECT_NEAR(r.pitch_rad, expected.pitch_rad, 1e-15);
      EXPECT_NEAR(std::remainder(r.yaw_rad - expected.yaw_rad, 2 * std::numbers::pi), 0, 4e-15);
    }
    EXPECT_FALSE(reader.Next(r));
  }
}

TEST(TrajectoryWriter, AWriterNotCommittedLeavesNoFileAndDetectIsNotAFormatToWrite) {
  TempDir dir;
  {
    TrajectoryWriter writer(dir / "t.csv", TrajectoryFormat::kCsv);
    writer.Append(Records()[0]);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_THROW(TrajectoryWriter(dir / "t", TrajectoryFormat::kDetect), std::invalid_argument);
}

TEST(WriteEvents, WritesTheColumnsSightingsReadsInDegreesWithIdsQuotedWhenTheyNeedIt) {
  TempDir dir;
  WriteEvents(dir / "e.csv", {{12.25, 0.5, 0.25, 4321.5, "A", "N1"}, {12.75, -0.1, 1.0, 5000, "B, north", ""}});
  CsvReader csv(dir / "e.csv");
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.Number(csv.RequireColumn("time_s")), 12.25);
  EXPECT_DOUBLE_EQ(csv.Number(csv.RequireColumn("gimbal_azimuth_deg")), 0.5 / kRadPerDeg);
  EXPECT_DOUBLE_EQ(csv.Number(csv.RequireColumn("gimbal_pitch_deg")), 0.25 / kRadPerDeg);
  EXPECT_EQ(csv.Number(csv.RequireColumn("range_m")), 4321.5);
  EXPECT_EQ(csv.field(csv.RequireColumn("target_id")), "A");
  EXPECT_EQ(csv.field(csv.RequireColumn("route")), "N1");
  ASSERT_TRUE(csv.Next());
  EXPECT_EQ(csv.field(csv.RequireColumn("target_id")), "B, north");
  EXPECT_EQ(csv.field(csv.RequireColumn("route")), "");
  EXPECT_FALSE(csv.Next());
}

TEST(TrajectoryReader, ACsvMissingTheTimeColumnIsReportedAsThatAndNotAsAMalformedSbet) {
  TempDir dir;
  // A header without time_s (a POS export naming it "t") and rows long
  // enough that no time_s appears in the first 4 KiB.
  std::string text = "t,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg\n";
  while (text.size() < 8192) text += "1000.125,44.95,124.58,3000,1.5,2.25,80\n";
  const std::string path = dir.Write("pos.csv", text);
  EXPECT_THAT(InputErrorOf([&] { TrajectoryReader reader(path); }),
              HasSubstr(path + ":1:1: missing column 'time_s' in the header row"));
  // Any SBET is still an SBET, whatever its first record's bytes.
  TrajectoryWriter writer(dir / "t.out", TrajectoryFormat::kSbet);
  writer.Append({44.0, {0.78, 2.17, 3000}, 0.01, 0.02, 0.5});
  writer.Commit();
  EXPECT_EQ(TrajectoryReader(dir / "t.out").format(), TrajectoryFormat::kSbet);
}

}  // namespace
}  // namespace eocal::io
