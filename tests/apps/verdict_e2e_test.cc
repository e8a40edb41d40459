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
using ::testing::Not;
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

// Case 5: a calibration from another aircraft (the same flight plan, other
// mounting errors). Before: validate RMS 27.6 -> 46.9 m and exit 0;
// locate CE90 0.15 m with errors of 48 m, blaming a moving target.
TEST_F(WrongInputs, AnotherAircraftsCalibrationDoesNotFitThisFlightAndValidateAndLocateSaySo) {
  std::string scenario = testing::ReadFile(eocal::testing::ExamplePath("modern_flight.yaml"));
  const std::string truth = "truth_deg: { pos_yaw: 0.206, pos_pitch: -0.198, pos_roll: -0.098, gimbal_azimuth: 0.061, "
                            "gimbal_pitch: 0.097 }";
  ASSERT_NE(scenario.find(truth), std::string::npos);
  scenario.replace(scenario.find(truth), truth.size(),
                   "truth_deg: { pos_yaw: -0.15, pos_pitch: 0.12, pos_roll: 0.21, gimbal_azimuth: -0.08, "
                   "gimbal_pitch: -0.13 }");
  std::ofstream(In("other.yaml")) << scenario;
  ASSERT_THAT(RunEocal({"simulate", In("other.yaml"), "-o", In("other"), "--seed", "77"}), testing::Succeeded());
  auto args = Calibrate(In("flight/measurements.csv"), In("flight/control_points.csv"));
  args.insert(args.end(), {"--holdout-routes", "V1,V2"});
  ASSERT_THAT(RunEocal(args), testing::Succeeded());

  // This aircraft's held-out routes: it fits; its solve routes: a warning
  // that they are a fit, with the --routes that validates.
  const std::vector<std::string> own = {"validate", "--measurements", In("flight/measurements.csv"), "--control-points",
                                        In("flight/control_points.csv"), "--calibration", In("cal.yaml")};
  const auto all = RunEocal(own);
  ASSERT_THAT(all, testing::Succeeded());
  EXPECT_THAT(all.out, StartsWith("verdict: the calibration fits this flight"));
  EXPECT_THAT(all.out, HasSubstr("warning: these sightings include the routes the calibration was solved from "
                                 "(E1,N1,O1,O2,S1,W1)"));
  EXPECT_THAT(all.out, HasSubstr("validate on the routes it held out: --routes V1,V2"));
  std::vector<std::string> held = own;
  held.insert(held.end(), {"--routes", "V1,V2", "--json", In("v.json")});
  const auto v = RunEocal(held);
  ASSERT_THAT(v, testing::Succeeded());
  // On routes it did not see, the errors are what the calibration predicts:
  // the mean chi-square per axis over n sightings is 1 +/- sqrt(2 / 3n)
  // (0.07 here) times its variance factor; 0.25 is 3.5 of those.
  const YAML::Node json = YAML::LoadFile(In("v.json"));
  EXPECT_NEAR(json["fit"]["ratio"].as<double>(), 1.0, 0.25);
  EXPECT_GT(json["fit"]["n"].as<int>(), 100);
  EXPECT_THAT(v.out, StartsWith("verdict: the calibration fits this flight"));
  EXPECT_THAT(v.out, Not(HasSubstr("warning: these sightings include")));
  EXPECT_THAT(v.out, HasSubstr("routes V1 V2"));
  std::vector<std::string> unknown = own;
  unknown.insert(unknown.end(), {"--routes", "V9"});
  EXPECT_THAT(RunEocal(unknown), testing::RefusedAsBadInput("--routes V9: no sighting of"));

  // The other aircraft's flight: exit 1, and the verdict first.
  const auto other = RunEocal({"validate", "--measurements", In("other/measurements.csv"), "--control-points",
                               In("other/control_points.csv"), "--calibration", In("cal.yaml")});
  EXPECT_THAT(other, testing::ExitedWith(1));
  EXPECT_THAT(other.out, StartsWith("verdict: this calibration does not fit this flight: it makes the errors larger "
                                    "than no correction"));
  const auto located = RunEocal({"locate", "--measurements", In("other/measurements.csv"), "--control-points",
                                 In("other/control_points.csv"), "--calibration", In("cal.yaml"), "-o", In("l.csv")});
  EXPECT_THAT(located, testing::ExitedWith(1));
  EXPECT_THAT(located.out, HasSubstr("warning: this calibration does not fit this flight: the control points are "
                                     "located"));
  // Its advice, run as printed, is the validation that says so.
  const std::string see = located.out.substr(located.out.find("see: ") + 5);
  const auto advice = testing::RunAdvice(see.substr(0, see.find('\n')));
  EXPECT_THAT(advice, testing::ExitedWith(1));
  EXPECT_THAT(advice.out, StartsWith("verdict: this calibration does not fit this flight"));
  // The same calibration on its own flight locates without a word of it.
  const auto own_located = RunEocal({"locate", "--measurements", In("flight/measurements.csv"), "--control-points",
                                     In("flight/control_points.csv"), "--calibration", In("cal.yaml"), "-o",
                                     In("l0.csv")});
  ASSERT_THAT(own_located, testing::Succeeded());
  EXPECT_THAT(own_located.out, Not(HasSubstr("does not fit")));
}

// Case 7: --estimate auto on a flight at one speed and without orbits.
// Before: time_offset_s 0.0541 +/- 0.0019 s (truth 0.045: 4.8 sigma), the
// lever arm it absorbed at correlation 0.988 only in the YAML. Now the
// alias is named, in the warnings and the verdict, with what to fly; the
// modern flight (two speeds, orbits) has no such alias.
TEST_F(WrongInputs, AOneSpeedFlightsLatencyIsNamedAsHoldingOnlyWithoutALeverArmWithTheSecondSpeedToFly) {
  std::string scenario = testing::ReadFile(eocal::testing::ExamplePath("modern_flight.yaml"));
  for (const std::string speed : {"speed_mps: 40,", "speed_mps: 80,"}) {
    for (std::size_t at; (at = scenario.find(speed)) != std::string::npos;) scenario.replace(at, speed.size(), "speed_mps: 60,");
  }
  for (const std::string orbit : {"  - { route: O1,", "  - { route: O2,"}) {
    const std::size_t at = scenario.find(orbit);
    ASSERT_NE(at, std::string::npos);
    scenario.erase(at, scenario.find('\n', scenario.find('\n', at) + 1) + 1 - at);  // the segment's two lines
  }
  std::ofstream(In("one_speed.yaml")) << scenario;
  ASSERT_THAT(RunEocal({"simulate", In("one_speed.yaml"), "-o", In("one")}), testing::Succeeded());
  auto args = Calibrate(In("one/measurements.csv"), In("one/control_points.csv"));
  args.insert(args.end(), {"--holdout-routes", "V1,V2"});
  const auto r = RunEocal(args);
  ASSERT_THAT(r, testing::Succeeded());
  const YAML::Node file = YAML::LoadFile(In("cal.yaml"));
  bool named = false;
  for (const YAML::Node& w : file["warnings"]) {
    named = named || w.as<std::string>().find("time_offset_s holds only if lever_arm_x_m is zero") != std::string::npos;
  }
  EXPECT_TRUE(named) << r.out.substr(0, 800);
  EXPECT_THAT(r.out, StartsWith("verdict: calibrated with warnings\n  cause: time_offset_s holds only if lever_arm_x_m "
                                "is zero"));
  EXPECT_THAT(r.out, HasSubstr("fly the lines at two speeds"));
  // Its report has no row of residuals against a speed it never changed.
  std::vector<std::string> report = args;
  report[0] = "report";
  report[report.size() - 3] = In("one.html");  // -o's value: the page, not the calibration
  const auto page = RunEocal(report);
  ASSERT_THAT(page, testing::Succeeded()) << page.err;
  const std::string html = testing::ReadFile(In("one.html"));
  EXPECT_THAT(html, HasSubstr("heading (deg)"));
  EXPECT_THAT(html, Not(HasSubstr("ground speed (m/s)")));

  auto modern = Calibrate(In("flight/measurements.csv"), In("flight/control_points.csv"));
  modern.insert(modern.end(), {"--holdout-routes", "V1,V2"});
  ASSERT_THAT(RunEocal(modern), testing::Succeeded());
  EXPECT_EQ(testing::ReadFile(In("cal.yaml")).find("time_offset_s holds only if"), std::string::npos);
}

// A 10 Hz flight whose POS errors wander in time, calibrated with a noise
// file that calls them independent: the model check (which takes the
// residuals as independent) then names terms the flight does not have, and
// its advice would be --estimate auto. The verdict's cause is the
// correlation and its next step the noise file's correlation times; with
// that file, neither.
TEST(CorrelatedErrors, AreTheVerdictsCauseBeforeTheTermsTheModelCheckNamesBecauseOfThem) {
  TempDir dir;
  ASSERT_THAT(RunEocal({"simulate", eocal::testing::ExamplePath("correlated_flight.yaml"), "-o", dir / "f"}),
              testing::Succeeded());
  auto calibrate = [&](const std::string& noise) {
    return RunEocal({"calibrate", "--measurements", dir / "f/measurements.csv", "--control-points",
                     dir / "f/control_points.csv", "--holdout-routes", "V1,V2", "--noise",
                     eocal::testing::ExamplePath(noise), "-o", dir / "c.yaml"});
  };
  const auto white = calibrate("noise_modern.yaml");
  ASSERT_THAT(white, testing::Succeeded());
  EXPECT_THAT(white.out, StartsWith("verdict: calibrated with warnings\n  cause: the residuals are correlated in time"));
  EXPECT_THAT(white.out, HasSubstr("the model is missing a term"));  // named, but not the cause
  EXPECT_EQ(testing::AdviceCommandIn(white.out), "");                  // not --estimate auto
  const auto honest = calibrate("correlated_noise.yaml");
  ASSERT_THAT(honest, testing::Succeeded());
  EXPECT_THAT(honest.out, Not(HasSubstr("cause: the residuals are correlated in time")));
}

}  // namespace
}  // namespace eocal
