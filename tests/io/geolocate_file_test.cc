#include "eocal/io/geolocate_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "eocal/io/csv_reader.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::ReadFile;
using testing::TempDir;

const std::string kInput =
    "# flight 7\n"
    "note,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
    "gimbal_pitch_deg,range_m,operator\n"
    "\"first, nadir\",44.95,124.58,3155,0,0,0,0,0,3000,ann\n"
    "second,44.95,124.58,3155,0,0,0,0,90,3000,bob\n";

TEST(GeolocateFile, KeepsEveryInputColumnAndRowOrderAndAppendsTheTarget) {
  TempDir dir;
  const std::string in = dir.Write("m.csv", kInput);
  const GeolocateFileSummary summary = GeolocateFile(in, dir / "t.csv", geo::Geolocator());
  EXPECT_EQ(summary.rows, 2u);

  CsvReader out(dir / "t.csv");
  EXPECT_EQ(out.header_text(),
            "note,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
            "gimbal_pitch_deg,range_m,operator,target_lat_deg,target_lon_deg,target_height_m");
  ASSERT_TRUE(out.Next());
  EXPECT_THAT(std::string(out.row_text()),
              ::testing::StartsWith("\"first, nadir\",44.95,124.58,3155,0,0,0,0,0,3000,ann,"));
  // Nadir: straight below, 3000 m down.
  EXPECT_NEAR(out.Number(out.RequireColumn("target_lat_deg")), 44.95, 1e-10);
  EXPECT_NEAR(out.Number(out.RequireColumn("target_lon_deg")), 124.58, 1e-10);
  EXPECT_NEAR(out.Number(out.RequireColumn("target_height_m")), 155, 1e-6);
  ASSERT_TRUE(out.Next());
  EXPECT_EQ(out.field(0), "second");
  EXPECT_GT(out.Number(out.RequireColumn("target_lat_deg")), 44.95);  // forward = north
  EXPECT_FALSE(out.Next());
}

TEST(GeolocateFile, RefusesToOverwriteItsInput) {
  TempDir dir;
  const std::string in = dir.Write("m.csv", kInput);
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(in, in, geo::Geolocator()); }),
              HasSubstr("would overwrite the input"));
  EXPECT_EQ(ReadFile(in), kInput);
}

TEST(GeolocateFile, BadRowHalfWayLeavesNoOutputAndThePreviousOneIntact) {
  TempDir dir;
  const std::string in = dir.Write("m.csv", kInput + "third,44.95,124.58,3155,0,0,0,0,0,-1,cy\n");
  const std::string out = dir.Write("t.csv", "yesterday's targets\n");
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(in, out, geo::Geolocator()); }),
              HasSubstr(in + ":5:"));
  EXPECT_EQ(ReadFile(out), "yesterday's targets\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            2);
}

TEST(GeolocateFile, RefusesAnInputThatAlreadyHasTargetColumns) {
  TempDir dir;
  const std::string in = dir.Write("m.csv",
                                   "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,"
                                   "gimbal_azimuth_deg,gimbal_pitch_deg,range_m,"
                                   "target_lat_deg\n");
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(in, dir / "t.csv", geo::Geolocator()); }),
              HasSubstr("already has a 'target_lat_deg' column"));
}

}  // namespace
}  // namespace eocal::io
