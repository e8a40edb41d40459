// The verdict of a calibration whose inputs are wrong: what a user would
// get wrong in a real flight's files (swapped coordinates, radians, logs on
// two clocks), each made from the modern example flight. Each is refused
// with its cause named first, nothing is written, and where the advice is a
// command, that command, run as printed, calibrates.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <numbers>
#include <yaml-cpp/yaml.h>

#include "eocal/io/csv_reader.h"
#include "eocal/io/number.h"
#include "testing/examples.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::RunEocal;
using testing::TempDir;

// `path`'s rows with `edit` applied to each (the header's columns by name),
// written to `out`.
void RewriteCsv(const std::string& path, const std::string& out,
                const std::function<void(std::map<std::string, std::string>&)>& edit) {
  io::CsvReader csv(path);
  std::vector<std::string> names;
  std::string header = csv.header_text(), text = header + "\n";
  for (std::size_t start = 0; start <= header.size();) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    names.push_back(header.substr(start, comma - start));
    start = comma + 1;
  }
  while (csv.Next()) {
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < names.size(); ++k) row[names[k]] = std::string(csv.field(static_cast<int>(k)));
    edit(row);
    for (std::size_t k = 0; k < names.size(); ++k) text += (k ? "," : "") + row[names[k]];
    text += "\n";
  }
  std::ofstream(out) << text;
}

std::string Times(const std::string& value, double factor) {
  std::string text;
  io::AppendDouble(std::stod(value) * factor, text);
  return text;
}

class WrongInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    ASSERT_THAT(RunEocal({"simulate", eocal::testing::ExamplePath("modern_flight.yaml"), "-o", *dir_ / "flight",
                          "--raw"}),
                testing::Succeeded());
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string In(const std::string& name) { return *dir_ / name; }
  static std::vector<std::string> Calibrate(const std::string& measurements, const std::string& points) {
    return {"calibrate", "--measurements", measurements, "--control-points", points, "--noise",
            eocal::testing::ExamplePath("noise_modern.yaml"), "--estimate", "auto", "-o", In("cal.yaml")};
  }
  // The refusal every case shares; returns its output.
  static std::string ExpectFailedWith(const std::vector<std::string>& args, const std::string& cause) {
    std::filesystem::remove(In("cal.yaml"));
    const auto r = RunEocal(args);
    EXPECT_THAT(r, testing::ExitedWith(1));
    EXPECT_THAT(r.out, StartsWith("verdict: failed\n  cause: " + cause)) << r.out.substr(0, 400);
    EXPECT_THAT(r.err, HasSubstr("eocal: calibration failed: " + cause));
    EXPECT_FALSE(std::filesystem::exists(In("cal.yaml")));
    return r.out;
  }
  // The advice's command, run as printed, calibrates.
  static void ExpectTheAdviceCalibrates(const std::string& out) {
    const std::string advice = testing::AdviceCommandIn(out);
    ASSERT_NE(advice, "") << out.substr(0, 600);
    const auto rerun = testing::RunAdvice(advice);
    ASSERT_THAT(rerun, testing::Succeeded()) << advice;
    EXPECT_THAT(rerun.out, StartsWith("verdict: calibrated")) << rerun.out.substr(0, 300);
    EXPECT_THAT(YAML::LoadFile(In("cal.yaml"))["status"].as<std::string>(), StartsWith("calibrated"));
  }
  static TempDir* dir_;
};

TempDir* WrongInputs::dir_ = nullptr;

// Case 1: longitudes near 11.6 deg, where a swapped pair is still a place;
// the control points' latitude and longitude swapped. Before: exit 1 with a
// file holding pos_yaw -46,624 deg, which geolocate then applied.
TEST_F(WrongInputs, ControlPointsWithLatitudeAndLongitudeSwappedAreNamedAndTheFixWorks) {
  const auto shift = [](std::map<std::string, std::string>& row) {
    std::string lon;
    io::AppendDouble(std::stod(row["lon_deg"]) - 112.98, lon);  // the same flight, 113 deg further west
    row["lon_deg"] = lon;
  };
  RewriteCsv(In("flight/measurements.csv"), In("m11.csv"), shift);
  RewriteCsv(In("flight/control_points.csv"), In("g11.csv"), [&](std::map<std::string, std::string>& row) {
    shift(row);
    std::swap(row["lat_deg"], row["lon_deg"]);
  });
  const std::string out = ExpectFailedWith(Calibrate(In("m11.csv"), In("g11.csv")),
                                           "the control points' lat_deg and lon_deg look swapped");
  EXPECT_THAT(out, HasSubstr("is not an installation angle"));  // what it did to the solve, after
  ExpectTheAdviceCalibrates(out);
  EXPECT_TRUE(std::filesystem::exists(In("g11.swapped.csv")));
}

// Case 2: radians in some angle columns only (the reader's own check needs
// all five within 2 pi). Before: gimbal columns gave a file with pos_yaw
// -219 deg; roll and pitch, exit 0 with advice to add a latency.
TEST_F(WrongInputs, AngleColumnsInRadiansAreNamedColumnByColumnAndTheFixWorks) {
  const double to_radians = std::numbers::pi / 180;
  for (const auto& [columns, name] : {std::pair{std::vector<std::string>{"gimbal_azimuth_deg", "gimbal_pitch_deg"}, "mg.csv"},
                                      std::pair{std::vector<std::string>{"roll_deg", "pitch_deg"}, "mrp.csv"}}) {
    RewriteCsv(In("flight/measurements.csv"), In(name), [&](std::map<std::string, std::string>& row) {
      for (const std::string& c : columns) row[c] = Times(row[c], to_radians);
    });
    const std::string out = ExpectFailedWith(Calibrate(In(name), In("flight/control_points.csv")),
                                             "the measurements' " + columns[0] + ", " + columns[1] +
                                                 " look to be in radians, not degrees");
    ExpectTheAdviceCalibrates(out);
  }
}

// An 18 s clock offset between the POS's log and the sensor's (GPS time
// against UTC). Before: 100 % outliers, pos_yaw 22.8 deg, exit 0.
TEST_F(WrongInputs, LogsOnTwoClocksAreNamedWithTheOffsetBetweenThem) {
  RewriteCsv(In("flight/events.csv"), In("events18.csv"), [](std::map<std::string, std::string>& row) {
    std::string t;
    io::AppendDouble(std::stod(row["time_s"]) + 18, t);
    row["time_s"] = t;
  });
  ASSERT_THAT(RunEocal({"sightings", "--trajectory", In("flight/trajectory.csv"), "--events", In("events18.csv"),
                        "-o", In("joined18.csv"), "--skip-gaps"}),
              testing::Succeeded());
  const std::string out = ExpectFailedWith(Calibrate(In("joined18.csv"), In("flight/control_points.csv")),
                                           "the POS's log and the sensor's look 1");
  // The offset within a second of the truth (the turns at the lines' ends,
  // where 18 s reaches, bias it a little), and its likely cause.
  const std::size_t at = out.find("look ") + 5;
  EXPECT_NEAR(std::stod(out.substr(at)), 18, 1) << out.substr(0, 300);
  EXPECT_THAT(out, HasSubstr("taken "));
  EXPECT_THAT(out, HasSubstr("s earlier than logged"));
  EXPECT_THAT(out, HasSubstr("18 s is GPS time less UTC"));
  // The logs joined again on one clock, as the advice says, calibrate.
  ASSERT_THAT(RunEocal({"sightings", "--trajectory", In("flight/trajectory.csv"), "--events",
                        In("flight/events.csv"), "-o", In("joined.csv")}),
              testing::Succeeded());
  ASSERT_THAT(RunEocal(Calibrate(In("joined.csv"), In("flight/control_points.csv"))), testing::Succeeded());
}

}  // namespace
}  // namespace eocal
