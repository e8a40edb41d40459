#include "eocal/io/measurements.h"
#include "eocal/geo/units.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include <numbers>

#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

using geo::kRadPerDeg;
const std::string kHeader =
    "target_id,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
    "gimbal_pitch_deg,range_m\n";
const std::string kGoodRow = "P3,44.95,124.58,3155,1,2,90,45,30,5000\n";

TEST(Measurements, ReadsDegreesAsRadiansAndOptionalColumns) {
  TempDir dir;
  const std::string p = dir.Write(
      "m.csv",
      "# a flight\n"
      "range_m,route,gimbal_pitch_deg,gimbal_azimuth_deg,yaw_deg,pitch_deg,roll_deg,height_m,"
      "lon_deg,lat_deg,time_s,target_id,extra\n"
      "5000,L1,30,45,90,2,1,3155,124.58,44.95,12.5, P3 ,x\n"
      "4000,,30,45,90,2,1,3155,-10,-44.95,,,y\n");
  const std::vector<Measurement> rows = ReadMeasurements(p);
  ASSERT_EQ(rows.size(), 2u);
  const geo::Sighting& s = rows[0].sighting;
  EXPECT_DOUBLE_EQ(s.lat_rad, 44.95 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(s.lon_rad, 124.58 * kRadPerDeg);
  EXPECT_EQ(s.height_m, 3155);
  EXPECT_DOUBLE_EQ(s.roll_rad, 1 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(s.pitch_rad, 2 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(s.yaw_rad, 90 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(s.gimbal_azimuth_rad, 45 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(s.gimbal_pitch_rad, 30 * kRadPerDeg);
  EXPECT_EQ(s.range_m, 5000);
  EXPECT_EQ(rows[0].target_id, "P3");
  EXPECT_EQ(rows[0].route, "L1");
  EXPECT_EQ(rows[0].time_s, 12.5);
  EXPECT_EQ(rows[0].line, 3u);
  EXPECT_EQ(rows[1].target_id, "");
  EXPECT_FALSE(rows[1].time_s.has_value());
  EXPECT_EQ(rows[1].line, 4u);
}

TEST(Measurements, PerRowSigmasAreReadInInternalUnitsAndAnEmptyCellLeavesTheNoiseFiles) {
  TempDir dir;
  const std::string p = dir.Write("m.csv", "target_id,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,"
                                           "gimbal_azimuth_deg,gimbal_pitch_deg,range_m,sigma_north_m,sigma_east_m,"
                                           "sigma_yaw_deg\n"
                                           "P3,45,124.58,3155,1,2,90,45,30,5000,0.1,0.2,0.008\n"
                                           "P3,45,124.58,3155,1,2,91,45,30,5000,,0.2,\n");
  MeasurementReader reader(p);
  EXPECT_TRUE(reader.has_row_sigma());
  Measurement m;
  ASSERT_TRUE(reader.Next(m));
  // At 45 deg the meridional radius is 6,367,382 m and the transverse 6,388,838 m (WGS-84).
  EXPECT_NEAR(m.row_sigma[geo::IndexOf(geo::Quantity::kLat)], 0.1 / (6367381.8 + 3155), 1e-14);
  EXPECT_NEAR(m.row_sigma[geo::IndexOf(geo::Quantity::kLon)], 0.2 / ((6388838.3 + 3155) * std::cos(M_PI / 4)), 1e-14);
  EXPECT_DOUBLE_EQ(m.row_sigma[geo::IndexOf(geo::Quantity::kYaw)], 0.008 * kRadPerDeg);
  EXPECT_TRUE(std::isnan(m.row_sigma[geo::IndexOf(geo::Quantity::kRoll)]));  // no column
  ASSERT_TRUE(reader.Next(m));
  EXPECT_TRUE(std::isnan(m.row_sigma[geo::IndexOf(geo::Quantity::kLat)]));  // an empty cell
  EXPECT_TRUE(std::isnan(m.row_sigma[geo::IndexOf(geo::Quantity::kYaw)]));
  const std::string bad = dir.Write("bad.csv", kHeader.substr(0, kHeader.size() - 1) + ",sigma_roll_deg\n" +
                                                   kGoodRow.substr(0, kGoodRow.size() - 1) + ",-0.1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadMeasurements(bad); }),
              HasSubstr(bad + ":2:40: column 'sigma_roll_deg' value '-0.1': a standard deviation must be >= 0"));
}

TEST(Measurements, WriteThenReadGivesTheSameRows) {
  TempDir dir;
  Measurement m;
  m.sighting = {0.78, 2.17, 3155.5, 0.01, -0.02, 1.6, -2.9, 0.8, 5432.1};
  m.target_id = "P,1";  // needs quoting
  m.route = "L1";
  m.time_s = 3.25;
  WriteMeasurements(dir / "m.csv", {m, m});
  const std::vector<Measurement> back = ReadMeasurements(dir / "m.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].target_id, "P,1");
  EXPECT_EQ(back[0].time_s, 3.25);
  // Degrees written in shortest exact form: one rounding each way at most.
  EXPECT_DOUBLE_EQ(back[1].sighting.lat_rad, m.sighting.lat_rad);
  EXPECT_DOUBLE_EQ(back[1].sighting.gimbal_azimuth_rad, m.sighting.gimbal_azimuth_rad);
  EXPECT_EQ(back[1].sighting.range_m, m.sighting.range_m);
}

TEST(Measurements, AHeadingPastAWholeTurnIsWrittenAsTheSameDirectionTheReaderAccepts) {
  TempDir dir;
  Measurement m;
  m.sighting = {0.78, 2.17, 3155.5, 0.01, -0.02, 360.016 * geo::kRadPerDeg, -361.5 * geo::kRadPerDeg, 0.8, 5432.1};
  WriteMeasurements(dir / "m.csv", {m});
  const std::vector<Measurement> back = ReadMeasurements(dir / "m.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].sighting.yaw_rad * geo::kDegPerRad, 0.016, 1e-9);
  EXPECT_NEAR(back[0].sighting.gimbal_azimuth_rad * geo::kDegPerRad, -1.5, 1e-9);
}

TEST(Measurements, MissingColumnIsNamed) {
  TempDir dir;
  const std::string p = dir.Write("m.csv", "lat_deg,lon_deg\n");
  EXPECT_EQ(InputErrorOf([&] { ReadMeasurements(p); }),
            p + ":1:1: missing columns 'height_m', 'roll_deg', 'pitch_deg', 'yaw_deg', 'gimbal_azimuth_deg', "
                "'gimbal_pitch_deg', 'range_m' in the header row");
  // Another convention is said so: ';' separators, upper-case names.
  const std::string semicolons = dir.Write("s.csv", "lat_deg;lon_deg;height_m\n1;2;3\n");
  EXPECT_THAT(InputErrorOf([&] { ReadMeasurements(semicolons); }),
              HasSubstr("(the header row is one column holding ';': eocal reads comma-separated columns)"));
  const std::string upper = dir.Write(
      "u.csv", "LAT_DEG,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n");
  EXPECT_EQ(InputErrorOf([&] { ReadMeasurements(upper); }),
            upper + ":1:1: missing column 'lat_deg' in the header row (column names are lower case: the header has "
                    "'LAT_DEG')");
}

TEST(Measurements, TargetIdColumnIsRequiredOnlyWhenAskedFor) {
  TempDir dir;
  const std::string header_without_id = kHeader.substr(kHeader.find(',') + 1);
  const std::string p =
      dir.Write("m.csv", header_without_id + "44.95,124.58,3155,1,2,90,45,30,5000\n");
  EXPECT_EQ(ReadMeasurements(p).size(), 1u);
  EXPECT_THAT(InputErrorOf([&] { ReadMeasurements(p, {.require_target_id = true}); }),
              HasSubstr("missing column 'target_id'"));
}

struct BadValue {
  const char* name;
  std::string row;       // replaces the good row
  std::string expected;  // ":line:column: column 'name' value 'v': problem"
};

class MeasurementsBadValue : public ::testing::TestWithParam<BadValue> {};

TEST_P(MeasurementsBadValue, IsRefusedNamingLineColumnAndValue) {
  TempDir dir;
  const std::string p = dir.Write("m.csv", kHeader + kGoodRow + GetParam().row);
  EXPECT_EQ(InputErrorOf([&] { ReadMeasurements(p); }), p + GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(
    EveryRule, MeasurementsBadValue,
    ::testing::Values(
        BadValue{"EmptyNumber", "P3,44.95,124.58,,1,2,90,45,30,5000\n",
                 ":3:17: column 'height_m' value '': a number is required"},
        BadValue{"Unparsable", "P3,44.95,124.58,3155,1,2,east,45,30,5000\n",
                 ":3:26: column 'yaw_deg' value 'east': a number is required"},
        BadValue{"NaN", "P3,44.95,124.58,3155,nan,2,90,45,30,5000\n",
                 ":3:22: column 'roll_deg' value 'nan': not a finite number"},
        BadValue{"Inf", "P3,44.95,124.58,3155,1,2,90,45,30,inf\n",
                 ":3:35: column 'range_m' value 'inf': not a finite number"},
        BadValue{"LatitudeAbove90", "P3,90.5,124.58,3155,1,2,90,45,30,5000\n",
                 ":3:4: column 'lat_deg' value '90.5': latitude outside [-90, 90] degrees"},
        BadValue{"LatitudeBelowMinus90", "P3,-91,124.58,3155,1,2,90,45,30,5000\n",
                 ":3:4: column 'lat_deg' value '-91': latitude outside [-90, 90] degrees"},
        BadValue{"Longitude360", "P3,44.95,360,3155,1,2,90,45,30,5000\n",
                 ":3:10: column 'lon_deg' value '360': longitude outside [-180, 360) degrees"},
        BadValue{"LongitudeBelowMinus180", "P3,44.95,-180.5,3155,1,2,90,45,30,5000\n",
                 ":3:10: column 'lon_deg' value '-180.5': longitude outside [-180, 360) degrees"},
        BadValue{"RangeZero", "P3,44.95,124.58,3155,1,2,90,45,30,0\n",
                 ":3:35: column 'range_m' value '0': range must be > 0 metres"},
        BadValue{"RangeNegative", "P3,44.95,124.58,3155,1,2,90,45,30,-3\n",
                 ":3:35: column 'range_m' value '-3': range must be > 0 metres"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Measurements, LongitudeEdgesOfTheRangeAreAccepted) {
  TempDir dir;
  const std::string p =
      dir.Write("m.csv", kHeader + "P,0,-180,0,0,0,0,0,0,1\nP,0,359.999,0,0,0,0,0,0,1\n");
  EXPECT_EQ(ReadMeasurements(p).size(), 2u);
}

}  // namespace
}  // namespace eocal::io

namespace eocal::io {
namespace {

const std::string kMotionHeader =
    "target_id,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
    "gimbal_pitch_deg,range_m,vel_north_mps,vel_east_mps,vel_down_mps,roll_rate_dps,pitch_rate_dps,"
    "yaw_rate_dps\n";

TEST(Measurements, ReadsTheMotionColumnsVelocityInMetresPerSecondRatesAsRadiansPerSecond) {
  TempDir dir;
  MeasurementReader reader(dir.Write("m.csv", kMotionHeader + "P3,44.95,124.58,3155,1,2,90,45,30,5000,"
                                                              "-1.5,50,0.25,2,-0.5,3\n"));
  EXPECT_TRUE(reader.has_motion());
  Measurement m;
  ASSERT_TRUE(reader.Next(m));
  EXPECT_EQ(m.sighting.vel_north_mps, -1.5);
  EXPECT_EQ(m.sighting.vel_east_mps, 50);
  EXPECT_EQ(m.sighting.vel_down_mps, 0.25);
  EXPECT_DOUBLE_EQ(m.sighting.roll_rate_rps, 2 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(m.sighting.pitch_rate_rps, -0.5 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(m.sighting.yaw_rate_rps, 3 * kRadPerDeg);
  EXPECT_FALSE(MeasurementReader(dir.Write("plain.csv", kHeader + kGoodRow)).has_motion());
}

TEST(Measurements, MotionColumnsComeTogetherOrNotAtAll) {
  TempDir dir;
  const std::string p = dir.Write("m.csv", "# two\n" + kHeader.substr(0, kHeader.size() - 1) +
                                               ",vel_north_mps,yaw_rate_dps\n");
  EXPECT_EQ(InputErrorOf([&] { MeasurementReader reader(p); }),
            p + ":2: has vel_north_mps, yaw_rate_dps but not vel_east_mps, vel_down_mps, roll_rate_dps, "
                "pitch_rate_dps: the platform's velocity and attitude rates come together (all six or none)");
}

TEST(Measurements, AMotionValueThatIsNotAnAircraftsIsRefusedNamingItsColumn) {
  TempDir dir;
  const std::string p = dir.Write("m.csv", kMotionHeader + "P3,44.95,124.58,3155,1,2,90,45,30,5000,"
                                                           "0,180,0,2,0,3\nP3,44.95,124.58,3155,1,2,90,45,30,"
                                                           "5000,0,50,0,2,0,1500\n");
  EXPECT_THAT(InputErrorOf([&] { ReadMeasurements(p); }),
              HasSubstr(p + ":3:51: column 'yaw_rate_dps' value '1500': an attitude rate beyond +/-1000 deg/s"));
  const std::string empty = dir.Write("e.csv", kMotionHeader + "P3,44.95,124.58,3155,1,2,90,45,30,5000,,50,0,2,0,1\n");
  EXPECT_THAT(InputErrorOf([&] { ReadMeasurements(empty); }), HasSubstr("column 'vel_north_mps'"));
}

TEST(Measurements, TheMotionColumnsAreWrittenWhenAskedAndReadBackExactly) {
  TempDir dir;
  Measurement m;
  m.sighting = {0.78, 2.17, 3155.5, 0.01, -0.02, 1.6, -2.9, 0.8, 5432.1, 1.25, -49.5, 0.5, 0.031, -0.002, 0.017};
  WriteMeasurements(dir / "m.csv", {m}, /*with_motion=*/true);
  const std::vector<Measurement> back = ReadMeasurements(dir / "m.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].sighting.vel_east_mps, -49.5);
  EXPECT_NEAR(back[0].sighting.yaw_rate_rps, 0.017, 1e-17);
  const std::string why = "time_offset_s is estimated";
  WriteMeasurements(dir / "plain.csv", {m});
  const MeasurementReader plain(dir / "plain.csv");
  EXPECT_EQ(InputErrorOf([&] { RequireMotionColumns(plain, why); }),
            (dir / "plain.csv") + ":1: time_offset_s is estimated, which needs the platform's velocity and "
                                  "attitude rates, but the file has no vel_north_mps, vel_east_mps, vel_down_mps, "
                                  "roll_rate_dps, pitch_rate_dps, yaw_rate_dps columns");
}

}  // namespace
}  // namespace eocal::io
