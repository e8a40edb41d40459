// Every kind of bad input: exit status 2 and one line on standard error that
// names the file, the line and column, and the offending value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "testing/program_matchers.h"
#include "testing/run_program.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunEocal;
using testing::TempDir;

const std::string kHeader =
    "target_id,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
    "gimbal_pitch_deg,range_m\n";
const std::string kGoodRow = "P1,44.95,124.58,3155,1,2,90,45,30,5000\n";
const std::string kGoodCalibration =
    "format: eocal-calibration/1\nmethod: linear\nparameters_deg:\n  pos_yaw: 0.2\n"
    "  pos_pitch: 0\n  pos_roll: 0\n  gimbal_azimuth: 0\n  gimbal_pitch: 0\n";

struct Case {
  const char* name = "";
  std::string measurements = kHeader + kGoodRow;
  std::string control_points;  // "" = not passed
  std::string calibration;     // "" = not passed
  std::string expected;        // in the message, after "m.csv" etc.
};

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsTwoWithOneLineNamingWhereAndWhat) {
  const Case& c = GetParam();
  TempDir dir;
  std::vector<std::string> args = {"geolocate", "--measurements",
                                   dir.Write("m.csv", c.measurements), "-o", dir / "t.csv"};
  if (!c.control_points.empty()) {
    args.insert(args.end(), {"--control-points", dir.Write("g.csv", c.control_points)});
  }
  if (!c.calibration.empty()) {
    args.insert(args.end(), {"--calibration", dir.Write("c.yaml", c.calibration)});
  }
  const auto r = RunEocal(args);
  EXPECT_THAT(r, testing::RefusedAsBadInput(c.expected));
  EXPECT_THAT(r.err, ::testing::StartsWith("eocal: error: " + dir.path() + "/"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv")) << "no output on bad input";
}

Case Measurements(const char* name, const std::string& row, const std::string& expected) {
  Case c;
  c.name = name;
  c.measurements = kHeader + kGoodRow + row;
  c.expected = "m.csv" + expected;
  return c;
}

Case ControlPoints(const char* name, const std::string& text, const std::string& expected) {
  Case c;
  c.name = name;
  c.control_points = text;
  c.expected = "g.csv" + expected;
  return c;
}

Case Calibration(const char* name, const std::string& text, const std::string& expected) {
  Case c;
  c.name = name;
  c.calibration = text;
  c.expected = "c.yaml" + expected;
  return c;
}

INSTANTIATE_TEST_SUITE_P(
    Geolocate, BadInput,
    ::testing::Values(
        Measurements("UnparsableNumber", "P1,44.95,124.58,3155,1,2,north,45,30,5000\n",
                     ":3:26: column 'yaw_deg' value 'north': a number is required"),
        Measurements("NotPrintable", "P1,44.95,124.58,3155,1,2,9\x95" "0,45,30,5000\n",
                     ":3:26: column 'yaw_deg' value '9\\x950': a number is required"),
        Measurements("BeyondADouble", "P1,44.95,124.58,3155,1,2,90,45,30,1e400\n",
                     ":3:35: column 'range_m' value '1e400': beyond the range of a double"),
        Measurements("EmptyNumber", "P1,44.95,124.58,3155,1,2,90,45,,5000\n",
                     ":3:32: column 'gimbal_pitch_deg' value '': a number is required"),
        Measurements("NaN", "P1,NaN,124.58,3155,1,2,90,45,30,5000\n",
                     ":3:4: column 'lat_deg' value 'NaN': not a finite number"),
        Measurements("Inf", "P1,44.95,124.58,-inf,1,2,90,45,30,5000\n",
                     ":3:17: column 'height_m' value '-inf': not a finite number"),
        Measurements("LatitudeOutOfRange", "P1,-90.01,124.58,3155,1,2,90,45,30,5000\n",
                     ":3:4: column 'lat_deg' value '-90.01': latitude outside [-90, 90] degrees"),
        Measurements("LongitudeOutOfRange", "P1,44.95,360.5,3155,1,2,90,45,30,5000\n",
                     ":3:10: column 'lon_deg' value '360.5': longitude outside [-180, 360)"),
        Measurements("GimbalAzimuthBeyondATurn", "P1,44.95,124.58,3155,1,2,90,360.5,30,5000\n",
                     ":3:29: column 'gimbal_azimuth_deg' value '360.5': gimbal azimuth beyond +/-360 degrees"),
        Measurements("RangeNotPositive", "P1,44.95,124.58,3155,1,2,90,45,30,0\n",
                     ":3:35: column 'range_m' value '0': range must be > 0 metres"),
        Measurements("WrongFieldCount", "P1,44.95,124.58\n",
                     ":3: row has 3 fields but the header has 10"),
        Measurements("RollBeyond90", "P1,44.95,124.58,3155,95,2,90,45,30,5000\n",
                     ":3:22: column 'roll_deg' value '95': roll beyond +/-90 degrees is not flight"),
        Measurements("PitchBeyond90", "P1,44.95,124.58,3155,1,-91,90,45,30,5000\n",
                     ":3:24: column 'pitch_deg' value '-91': pitch beyond +/-90 degrees is not flight"),
        Measurements("YawBeyond360", "P1,44.95,124.58,3155,1,2,400,45,30,5000\n",
                     ":3:26: column 'yaw_deg' value '400': yaw beyond +/-360 degrees"),
        Measurements("GimbalPitchBeyond180", "P1,44.95,124.58,3155,1,2,90,45,190,5000\n",
                     ":3:32: column 'gimbal_pitch_deg' value '190': gimbal pitch beyond +/-180 degrees"),
        Measurements("NotText", std::string("P1,44.95,124.58,3155,1,2,90,45,30,5\0" "000\n", 38),
                     ":3:36: not a text file (a NUL byte)"),
        Case{"MissingColumn", "lat_deg,lon_deg\n1,2\n", "", "",
             "m.csv:1:1: missing columns 'height_m', 'roll_deg', 'pitch_deg', 'yaw_deg', 'gimbal_azimuth_deg', "
             "'gimbal_pitch_deg', 'range_m' in the header row"},
        Case{"EmptyFile", "", "", "", "m.csv:1: empty file"},
        ControlPoints("DuplicateControlPointId",
                      "id,lat_deg,lon_deg,height_m\nP1,44.9,124.5,155\nP1,44.9,124.5,156\n",
                      ":3:1: column 'id' value 'P1': duplicate id, first defined on line 2"),
        Calibration("CalibrationWithoutFormat", "method: linear\n", ":1:1: missing key 'format'"),
        Calibration("CalibrationOfNewerVersion", "format: eocal-calibration/9\n",
                    ":1:9: key 'format' value 'eocal-calibration/9': a newer format than this eocal "
                    "reads"),
        Calibration("CalibrationValueOfWrongType",
                    kGoodCalibration.substr(0, kGoodCalibration.find("  pos_pitch")) +
                        "  pos_pitch: {deg: 1}\n",
                    ":5:14: key 'parameters_deg.pos_pitch': expected a finite number, found a "
                    "mapping"),
        Calibration("CalibrationEmpty", " \n", ":1:1: empty file")),
    [](const auto& info) { return std::string(info.param.name); });

TEST(BadInputFiles, TimeInAnyOrderIsReadButANonFiniteTimeIsRefused) {
  TempDir dir;
  // Files come sorted by target or route, or join sorties whose clocks
  // restart: time going backwards is no error.
  const std::string m = dir.Write("m.csv", "time_s," + kHeader + "10," + kGoodRow + "9.5," + kGoodRow);
  const auto r = RunEocal({"geolocate", "--measurements", m, "-o", dir / "t.csv"});
  EXPECT_THAT(r, testing::Succeeded());
  const std::string nan = dir.Write("nan.csv", "time_s," + kHeader + "10," + kGoodRow + "nan," + kGoodRow);
  const auto n = RunEocal({"geolocate", "--measurements", nan, "-o", dir / "n.csv"});
  EXPECT_THAT(n, testing::RefusedAsBadInput(nan + ":3:1: column 'time_s' value 'nan': not a finite number"));
  EXPECT_FALSE(std::filesystem::exists(dir / "n.csv"));
}

TEST(BadInputFiles, AnglesThatLookLikeRadiansAreRefusedNotGuessed) {
  TempDir dir;
  std::string rows;
  for (int i = 0; i < 12; ++i) {
    // roll, pitch, yaw, azimuth, gimbal pitch in radians: all within 2 pi, yaw varying by 3.
    rows += "P1,44.95,124.58,3155,0.01,0.02," + std::to_string(0.25 * i) + ",0.7,0.5,5000\n";
  }
  const std::string m = dir.Write("m.csv", kHeader + rows);
  const auto r = RunEocal({"geolocate", "--measurements", m, "-o", dir / "t.csv"});
  EXPECT_THAT(r, testing::RefusedAsBadInput("look like radians, but the columns are degrees"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
}

TEST(BadInputFiles, AFolderIsNotAnInputFile) {
  TempDir dir;
  std::filesystem::create_directory(dir / "m.csv");
  const auto r = RunEocal({"geolocate", "--measurements", dir / "m.csv", "-o", dir / "t.csv"});
  EXPECT_THAT(r, testing::ExitedWith(2));
  EXPECT_EQ(r.err, "eocal: error: " + (dir / "m.csv") + ": is a folder, not a file\n");
}

TEST(BadInputFiles, MissingInputFileIsNamed) {
  TempDir dir;
  const auto r = RunEocal({"geolocate", "--measurements", dir / "absent.csv", "-o", dir / "t.csv"});
  EXPECT_THAT(r, testing::ExitedWith(2));
  EXPECT_EQ(r.err, "eocal: error: " + (dir / "absent.csv") +
                       ": cannot open for reading: No such file or directory\n");
}

TEST(BadInputFiles, OutputThatNamesTheInputIsRefusedAndTheInputIsUntouched) {
  TempDir dir;
  const std::string m = dir.Write("m.csv", kHeader + kGoodRow);
  const auto r = RunEocal({"geolocate", "--measurements", m, "-o", m});
  EXPECT_THAT(r, testing::RefusedAsBadInput("would overwrite the input"));
  EXPECT_EQ(ReadFile(m), kHeader + kGoodRow);
}

TEST(BadInputFiles, OutputInAMissingFolderIsRefused) {
  TempDir dir;
  const std::string m = dir.Write("m.csv", kHeader + kGoodRow);
  const auto r = RunEocal({"geolocate", "--measurements", m, "-o", dir / "no/such/t.csv"});
  EXPECT_THAT(r, testing::RefusedAsBadInput("cannot create output in folder"));
}

}  // namespace
}  // namespace eocal
