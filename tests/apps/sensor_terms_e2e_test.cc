// The extended sensor model through the program (docs/geometry.md, the terms):
// format 1 files give the targets they always gave, format 2 files carry and
// apply every term, and --estimate and --model say what is free and held.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <set>

#include "eocal/io/calibration_file.h"
#include "eocal/io/csv_reader.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadFile;
using testing::RunEocal;
using testing::TempDir;

const std::string kFlight = eocal::testing::ExamplePath("flight");
const std::string kMeasurements = kFlight + "/measurements.csv";
const std::string kControlPoints = kFlight + "/control_points.csv";
const std::string kData = std::string(EOCAL_SOURCE_DIR) + "/tests/apps/data";

// Every row's target in ECEF-free terms: latitude, longitude (deg), height (m).
std::vector<Eigen::Vector3d> Targets(const std::string& path) {
  io::CsvReader csv(path);
  const int lat = csv.RequireColumn("target_lat_deg"), lon = csv.RequireColumn("target_lon_deg"),
            h = csv.RequireColumn("target_height_m");
  std::vector<Eigen::Vector3d> t;
  while (csv.Next()) t.emplace_back(csv.Number(lat), csv.Number(lon), csv.Number(h));
  return t;
}

TEST(SensorTerms, AFormatOneCalibrationStillGivesTheTargetsItGaveByteForByte) {
  // Guards: format 1 (with its lever_arm_m) read as the same terms, and the
  // chain's five-angle path unchanged by the extended model.
  TempDir dir;
  const auto r = RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration",
                           kData + "/calibration_format1.yaml", "--control-points", kControlPoints, "-o",
                           dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_EQ(ReadFile(dir / "t.csv"), ReadFile(kData + "/format1_targets.csv"));
}

TEST(SensorTerms, TheSameValuesInFormatTwoGiveTheSameTargets) {
  TempDir dir;
  io::CalibrationFile c = io::ReadCalibrationFile(kData + "/calibration_format1.yaml");
  io::WriteCalibrationFile(dir / "c2.yaml", c);
  EXPECT_THAT(ReadFile(dir / "c2.yaml"), HasSubstr("format: eocal-calibration/2\n"));
  EXPECT_THAT(ReadFile(dir / "c2.yaml"), HasSubstr("lever_arm_z_m: 0.48\n"));
  const auto r = RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration", dir / "c2.yaml",
                           "--control-points", kControlPoints, "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_EQ(ReadFile(dir / "t.csv"), ReadFile(kData + "/format1_targets.csv"));
}

TEST(SensorTerms, GeolocateAppliesARangeBiasAlongEveryLineOfSight) {
  TempDir dir;
  io::CalibrationFile zero, biased;
  geo::At(biased.values, geo::Term::kRangeBias) = 10.0;
  io::WriteCalibrationFile(dir / "zero.yaml", zero);
  io::WriteCalibrationFile(dir / "biased.yaml", biased);
  for (const char* name : {"zero", "biased"}) {
    const auto r = RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration",
                             dir / (std::string(name) + ".yaml"), "-o", dir / (std::string(name) + ".csv")});
    ASSERT_THAT(r, testing::Succeeded());
  }
  const std::vector<Eigen::Vector3d> a = Targets(dir / "zero.csv"), b = Targets(dir / "biased.csv");
  ASSERT_EQ(a.size(), 160u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Degrees to metres near 45 N: 111.1 km per degree of latitude, 78.7 of longitude.
    const Eigen::Vector3d d((b[i][1] - a[i][1]) * 78.7e3, (b[i][0] - a[i][0]) * 111.1e3, b[i][2] - a[i][2]);
    EXPECT_NEAR(d.norm(), 10.0, 0.02) << "row " << i;
    EXPECT_LT(d.z(), 0) << "a longer range puts the target further down the line of sight";
  }
}

TEST(SensorTerms, CalibrateWritesFormatTwoWithEveryTermAndTheEstimatedOnesStd) {
  TempDir dir;
  const auto r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                           "--estimate", "pos_pitch,pos_roll,gimbal_pitch,range_bias_m,lever_arm_y_m",
                           "--method", "nonlinear", "-o", dir / "c.yaml"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("range_bias_m (m)"));
  const YAML::Node yaml = YAML::LoadFile(dir / "c.yaml");
  EXPECT_EQ(yaml["format"].as<std::string>(), "eocal-calibration/2");
  ASSERT_EQ(yaml["estimated"].size(), 5u);
  EXPECT_EQ(yaml["estimated"][3].as<std::string>(), "range_bias_m");
  EXPECT_EQ(yaml["correlation"].size(), 5u);
  EXPECT_EQ(yaml["terms"].size(), 9u) << "every other term of the model, estimated or held";
  EXPECT_GT(yaml["std"]["range_bias_m"].as<double>(), 0);
  EXPECT_EQ(yaml["std_deg"]["pos_yaw"].as<double>(), 0) << "held fixed";
  EXPECT_EQ(yaml["parameters_deg"]["pos_yaw"].as<double>(), 0);
  const io::CalibrationFile back = io::ReadCalibrationFile(dir / "c.yaml");
  EXPECT_EQ(back.estimated.size(), 5u);
  EXPECT_NE(geo::At(back.values, geo::Term::kRangeBias), 0.0);
}

TEST(SensorTerms, ModelHoldsTheTermsNotEstimatedAtItsValues) {
  TempDir dir;
  io::CalibrationFile model;
  geo::At(model.values, geo::Term::kRangeBias) = 4.5;
  geo::At(model.values, geo::Term::kLeverArmX) = 0.3;
  io::WriteCalibrationFile(dir / "model.yaml", model);
  const auto r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                           "--model", dir / "model.yaml", "--lever-arm-m", "0.1,0.2,0.3", "-o", dir / "c.yaml"});
  ASSERT_THAT(r, testing::Succeeded());
  const io::CalibrationFile c = io::ReadCalibrationFile(dir / "c.yaml");
  EXPECT_EQ(geo::At(c.values, geo::Term::kRangeBias), 4.5);
  EXPECT_EQ(geo::At(c.values, geo::Term::kLeverArmX), 0.1) << "--lever-arm-m overrides the model's";
  EXPECT_EQ(geo::At(c.values, geo::Term::kLeverArmZ), 0.3);
  EXPECT_EQ(c.estimated.size(), 5u);
}

TEST(SensorTerms, BadTermsAndTheLatencyWithoutMotionColumnsAreBadInput) {
  TempDir dir;
  const std::vector<std::string> base = {"calibrate", "--measurements", kMeasurements, "--control-points",
                                         kControlPoints, "-o", dir / "c.yaml"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunEocal(args);
  };
  const auto unknown = with({"--estimate", "pos_yaw,range_bias"});
  EXPECT_THAT(unknown, testing::RefusedAsBadInput("--estimate: 'range_bias' is not a term of the sensor model (pos_yaw,"));
  const auto twice = with({"--estimate", "pos_yaw,pos_yaw"});
  EXPECT_THAT(twice, testing::RefusedAsBadInput("'pos_yaw' is named twice"));
  const auto linear = with({"--estimate", "pos_yaw,range_bias_m", "--method", "linear"});
  EXPECT_THAT(linear, testing::RefusedAsBadInput("the linear method (the paper's) estimates exactly the five angles"));
  const auto latency = with({"--estimate", "pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,time_offset_s"});
  EXPECT_THAT(latency, testing::RefusedAsBadInput(kMeasurements + ":1: time_offset_s is estimated, which needs the platform's "
                                                     "velocity and attitude rates, but the file has no vel_north_mps"));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));

  io::CalibrationFile late;
  geo::At(late.values, geo::Term::kTimeOffset) = 0.05;
  io::WriteCalibrationFile(dir / "late.yaml", late);
  const auto geolocate = RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration", dir / "late.yaml",
                                   "-o", dir / "t.csv"});
  EXPECT_THAT(geolocate, testing::RefusedAsBadInput("the calibration's time_offset_s is 0.05 s, which needs"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
  const auto validate = RunEocal({"validate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                                  "--calibration", dir / "late.yaml"});
  EXPECT_THAT(validate, testing::RefusedAsBadInput("time_offset_s is held at 0.05 s, which needs"));
}

// examples/modern_flight.yaml: today's noise, a 45 ms latency, a 1.8 m range
// bias and a lever arm (0.45, 0, 0.3) m, flown at two speeds and two heights.
class ModernFlight : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto sim = RunEocal({"simulate", eocal::testing::ExamplePath("modern_flight.yaml"), "-o",
                               dir_ / "flight"});
    ASSERT_THAT(sim, testing::Succeeded());
  }
  std::vector<std::string> Calibrate(const std::string& output) const {
    return {"calibrate", "--measurements", dir_ / "flight/measurements.csv", "--control-points",
            dir_ / "flight/control_points.csv", "--noise",
            eocal::testing::ExamplePath("noise_modern.yaml"), "--holdout-routes", "V1,V2", "-o",
            dir_ / output};
  }
  TempDir dir_;
};

TEST_F(ModernFlight, TheFiveAngleFileNamesTheMissingTermsAndCallsTheRejectionAModelFailure) {
  auto args = Calibrate("five.yaml");
  args.push_back("--write-failed");
  const auto r = RunEocal(args);
  EXPECT_THAT(r, testing::ExitedWith(1));
  const YAML::Node file = YAML::LoadFile(dir_ / "five.yaml");
  EXPECT_EQ(file["status"].as<std::string>(), "model failure");
  // The robust solve sets most sightings aside: the check reruns on all.
  const YAML::Node check = file["model_check_all_sightings"];
  ASSERT_TRUE(check) << "no model failure recorded";
  EXPECT_EQ(check["sightings"].as<std::string>(), "all, plain loss");
  for (const char* key : {"range_bias_m", "time_offset_s", "lever_arm_x_m", "lever_arm_z_m"}) {
    EXPECT_TRUE(check["terms"][key]["flagged"].as<bool>()) << key;
  }
  for (const char* key : {"gimbal_collimation", "gimbal_axis_tilt", "lever_arm_y_m"}) {
    EXPECT_FALSE(check["terms"][key]["flagged"].as<bool>()) << key;  // absent from the data
  }
  EXPECT_THAT(r.out, HasSubstr("a model failure, not outliers"));
  EXPECT_THAT(r.out, HasSubstr("the model is missing a term (every sighting, plain loss): range_bias_m"));
}

// Case 3 of the verdicts: the five angles on a flight with a latency, a
// range bias and a lever arm. The verdict is the first line, the file is
// not written, the one next step is --estimate auto, and that command,
// run as printed, calibrates.
TEST_F(ModernFlight, AModelFailureComesFirstIsExitOneWritesNothingAndItsAdviceWorks) {
  const auto r = RunEocal(Calibrate("five.yaml"));
  EXPECT_THAT(r, testing::ExitedWith(1));
  EXPECT_EQ(r.out.rfind("verdict: model failure\n", 0), 0u) << r.out.substr(0, 300);
  EXPECT_THAT(r.err, HasSubstr("eocal: model failure: "));
  EXPECT_THAT(r.out, HasSubstr("calibration NOT written (status model failure)"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "five.yaml"));
  const std::string advice = testing::AdviceCommandIn(r.out);
  ASSERT_THAT(advice, HasSubstr("--estimate auto")) << r.out.substr(0, 600);
  const auto rerun = testing::RunAdvice(advice);
  ASSERT_THAT(rerun, testing::Succeeded());
  EXPECT_EQ(rerun.out.rfind("verdict: calibrated", 0), 0u) << rerun.out.substr(0, 300);
  const YAML::Node file = YAML::LoadFile(dir_ / "five.yaml");
  EXPECT_THAT(file["status"].as<std::string>(), ::testing::StartsWith("calibrated"));
  EXPECT_EQ(file["options"]["estimate"].as<std::string>(), "auto");
}

// A model failure written on request is refused by every command that
// would use it, unless told to accept it.
TEST_F(ModernFlight, AFileWrittenDespiteAModelFailureIsRefusedUnlessAccepted) {
  auto args = Calibrate("five.yaml");
  args.push_back("--write-failed");
  ASSERT_THAT(RunEocal(args), testing::ExitedWith(1));
  const std::string m = dir_ / "flight/measurements.csv", g = dir_ / "flight/control_points.csv";
  const std::string cal = dir_ / "five.yaml";
  const std::vector<std::vector<std::string>> users = {
      {"geolocate", "--measurements", m, "--calibration", cal, "-o", dir_ / "t.csv"},
      {"locate", "--measurements", m, "--calibration", cal, "-o", dir_ / "l.csv"},
      {"validate", "--measurements", m, "--control-points", g, "--calibration", cal},
      {"compare", cal, cal},
      {"calibrate", "--measurements", m, "--control-points", g, "--model", cal, "-o", dir_ / "m.yaml"},
  };
  for (std::vector<std::string> user : users) {
    const auto refused = RunEocal(user);
    EXPECT_THAT(refused, testing::ExitedWith(1)) << user[0];
    EXPECT_THAT(refused.err, HasSubstr(cal + ": the calibration's status is 'model failure'")) << user[0];
    EXPECT_THAT(refused.err, HasSubstr("--accept-status model-failure")) << user[0];
    if (user[0] == "calibrate") continue;  // its own verdict decides its exit
    user.insert(user.end(), {"--accept-status", "model-failure"});
    const auto accepted = RunEocal(user);
    EXPECT_THAT(accepted.err, Not(HasSubstr("the calibration's status is"))) << user[0];
    if (user[0] == "validate") {
      // Accepted, and tested: the five angles leave errors 3x what they
      // predict on a flight with a latency, a range bias and a lever arm.
      EXPECT_THAT(accepted, testing::ExitedWith(1));
      EXPECT_THAT(accepted.out, ::testing::StartsWith("verdict: this calibration does not fit this flight"));
      continue;
    }
    EXPECT_THAT(accepted, testing::Succeeded()) << user[0];
  }
}

// Case 4 of the verdicts: geolocate --uncertainty and locate without
// --noise used the paper's Table 1 although the calibration file records
// the noise it was solved with (median CE90 23.3 m instead of 0.99 m).
// Now the file's noise is the default: the same figures as --noise with
// that file, and far below Table 1's.
TEST_F(ModernFlight, GeolocateAndLocateTakeTheNoiseTheCalibrationWasSolvedWith) {
  auto args = Calibrate("auto.yaml");
  args.insert(args.end(), {"--estimate", "auto"});
  ASSERT_THAT(RunEocal(args), testing::Succeeded());
  const std::string m = dir_ / "flight/measurements.csv", cal = dir_ / "auto.yaml";
  const std::string modern = eocal::testing::ExamplePath("noise_modern.yaml");
  const std::string table1 = eocal::testing::ExamplePath("noise_table1.yaml");
  auto median_ce90 = [&](const std::vector<std::string>& extra, const std::string& out) {
    std::vector<std::string> g = {"geolocate", "--measurements", m, "--calibration", cal, "--uncertainty", "-o", out};
    g.insert(g.end(), extra.begin(), extra.end());
    const auto r = RunEocal(g);
    EXPECT_THAT(r, testing::Succeeded());
    io::CsvReader csv(out);
    const int column = csv.RequireColumn("ce90_m");
    std::vector<double> ce90;
    while (csv.Next()) ce90.push_back(std::stod(std::string(csv.field(column))));
    std::nth_element(ce90.begin(), ce90.begin() + ce90.size() / 2, ce90.end());
    return std::pair{ce90[ce90.size() / 2], r.out};
  };
  const auto [by_default, out] = median_ce90({}, dir_ / "t0.csv");
  const auto [given, unused] = median_ce90({"--noise", modern}, dir_ / "t1.csv");
  const auto [paper, unused2] = median_ce90({"--noise", table1}, dir_ / "t2.csv");
  EXPECT_THAT(out, HasSubstr("the input noise (the noise " + cal + " was solved with)"));
  EXPECT_EQ(ReadFile(dir_ / "t0.csv"), ReadFile(dir_ / "t1.csv"));
  EXPECT_LT(by_default, paper / 5) << by_default << " m against Table 1's " << paper << " m";
  (void)given;

  const auto l0 = RunEocal({"locate", "--measurements", m, "--calibration", cal, "-o", dir_ / "l0.csv"});
  ASSERT_THAT(l0, testing::Succeeded());
  EXPECT_THAT(l0.out, HasSubstr("the sightings' noise: the noise " + cal + " was solved with"));
  ASSERT_THAT(RunEocal({"locate", "--measurements", m, "--calibration", cal, "--noise", modern, "-o", dir_ / "l1.csv"}),
              testing::Succeeded());
  EXPECT_EQ(ReadFile(dir_ / "l0.csv"), ReadFile(dir_ / "l1.csv"));
}

// Sightings without a laser range (contract section 10): an empty range_m
// is an angle-only sighting, which calibrate uses for its line of sight.
// The laser off on every other sighting, then on all: both calibrate the
// angles (the all-angle-only std never smaller), a range term asked of the
// all-angle-only flight is named as not measured, and geolocate, which
// places targets by their range, refuses such a row naming its line.
TEST_F(ModernFlight, AngleOnlySightingsCalibrateTheAnglesAndARangeTermAskedOfThemIsNamed) {
  const std::string text = ReadFile(dir_ / "flight/measurements.csv");
  const std::size_t header_end = text.find('\n');
  const std::string header = text.substr(0, header_end);
  int range_column = 0;
  for (std::size_t at = 0; at < header.find("range_m"); ++at) range_column += header[at] == ',';
  auto without_range = [&](int every) {
    std::string out = header + "\n";
    int row = 0;
    for (std::size_t start = header_end + 1; start < text.size();) {
      const std::size_t end = text.find('\n', start);
      std::string line = text.substr(start, end - start);
      if (row++ % every == 0) {
        std::size_t field = 0;
        for (int c = 0; c < range_column; ++c) field = line.find(',', field) + 1;
        line.erase(field, line.find(',', field) - field);
      }
      out += line + "\n";
      start = end + 1;
    }
    return out;
  };
  const std::string half = dir_.Write("half.csv", without_range(2)), none = dir_.Write("none.csv", without_range(1));
  auto calibrate = [&](const std::string& m, const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"calibrate", "--measurements", m, "--control-points",
                                     dir_ / "flight/control_points.csv", "--noise",
                                     eocal::testing::ExamplePath("noise_modern.yaml"), "-o", dir_ / out};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunEocal(args);
  };
  const auto h = calibrate(half, "half.yaml", {"--estimate", "auto"});
  ASSERT_THAT(h, testing::Succeeded());
  EXPECT_THAT(h.out, HasSubstr("590 sightings solved (295 of the file's without a range"));
  const auto n = calibrate(none, "none.yaml", {"--estimate", "auto"});
  ASSERT_THAT(n, testing::Succeeded());
  EXPECT_THAT(n.out, HasSubstr("(590 of the file's without a range"));
  const io::CalibrationFile a = io::ReadCalibrationFile(dir_ / "half.yaml"), b = io::ReadCalibrationFile(dir_ / "none.yaml");
  for (const geo::Term t : {geo::Term::kPosPitch, geo::Term::kPosRoll, geo::Term::kGimbalPitch}) {
    EXPECT_GE(geo::At(*b.std, t), 0.98 * geo::At(*a.std, t)) << geo::KeyOf(t);  // 2 % for the two solves' rounding
    EXPECT_NEAR(geo::At(b.values, t), geo::At(a.values, t), 4 * geo::At(*b.std, t)) << geo::KeyOf(t);
  }
  for (const geo::Term t : {geo::Term::kRangeBias, geo::Term::kRangeScale}) {
    EXPECT_EQ(std::find(b.estimated.begin(), b.estimated.end(), t), b.estimated.end()) << geo::KeyOf(t);
  }
  const auto asked = calibrate(none, "bias.yaml", {"--estimate", "pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,range_bias_m"});
  EXPECT_THAT(asked, testing::ExitedWith(1));
  EXPECT_THAT(asked.out, ::testing::StartsWith("verdict: failed\n  cause: the flight does not measure range_bias_m"));
  const auto v = RunEocal({"validate", "--measurements", half, "--control-points", dir_ / "flight/control_points.csv",
                           "--calibration", dir_ / "half.yaml"});
  ASSERT_THAT(v, testing::Succeeded());
  EXPECT_THAT(v.out, HasSubstr("(295 sightings)"));
  EXPECT_THAT(v.out, HasSubstr("note: 295 sightings have no range (angle-only)"));
  const auto g = RunEocal({"geolocate", "--measurements", half, "-o", dir_ / "t.csv"});
  EXPECT_THAT(g, testing::RefusedAsBadInput(half + ":2:"));
  EXPECT_THAT(g.err, HasSubstr("an empty range_m is an angle-only sighting"));
}

TEST_F(ModernFlight, AutoAddsTheTermsInTheDataRecoversThemAndTheReportShowsThePath) {
  const auto r = RunEocal([&] {
    auto args = Calibrate("auto.yaml");
    args.insert(args.end(), {"--estimate", "auto"});
    return args;
  }());
  ASSERT_THAT(r, testing::Succeeded());
  const YAML::Node file = YAML::LoadFile(dir_ / "auto.yaml");
  const YAML::Node truth = YAML::LoadFile(dir_ / "flight/truth.yaml");
  const YAML::Node path = file["auto_estimate"]["path"];
  ASSERT_TRUE(path && path.size() >= 2);
  std::set<std::string> added;
  for (std::size_t k = 1; k < path.size(); ++k) added.insert(path[k]["term"].as<std::string>());
  // The latency and the range bias are large and determined; the lever arm's
  // x and z are in the data too. Nothing absent from the data is added.
  EXPECT_TRUE(added.count("range_bias_m") && added.count("time_offset_s")) << ::testing::PrintToString(added);
  for (const std::string& key : added) {
    EXPECT_NE(truth["terms"][key].as<double>(), 0.0) << key << " was added but is not in the data";
    // Each added term within 4 of its reported sigmas of the truth.
    EXPECT_LT(std::abs(file["terms"][key].as<double>() - truth["terms"][key].as<double>()),
              4 * file["std"][key].as<double>())
        << key;
  }
  // Held out: from ~3 m with the five angles to the noise's ~0.9 m.
  const double first = path[0]["holdout_rms_m"].as<double>();
  const double last = path[path.size() - 1]["holdout_rms_m"].as<double>();
  EXPECT_LT(last, 0.4 * first) << first << " m -> " << last << " m";
  EXPECT_EQ(file["options"]["estimate"].as<std::string>(), "auto");
  EXPECT_THAT(r.out, HasSubstr("--estimate auto (3-D RMS after each step, held-out routes)"));

  auto report = Calibrate("report.html");
  report[0] = "report";
  report.insert(report.end(), {"--estimate", "auto"});
  const auto html = RunEocal(report);
  ASSERT_THAT(html, testing::Succeeded());
  const std::string page = ReadFile(dir_ / "report.html");
  EXPECT_THAT(page, HasSubstr("Terms chosen by --estimate auto"));
  EXPECT_THAT(page, HasSubstr("Model check: what the model is missing"));
  EXPECT_THAT(page, HasSubstr("<code>time_offset_s (s)</code>"));
  EXPECT_THAT(page, HasSubstr("<code>range_bias_m (m)</code>"));
  // The diagnostics that show a missing term: signed residuals in the
  // track frame with their running medians, and the estimates' 1-sigma bands.
  EXPECT_THAT(page, HasSubstr("signed residuals after correction: running median in red; per heading and speed, "
                              "the mean +/- 2 standard errors"));
  EXPECT_THAT(page, HasSubstr("ground speed (m/s)"));
  EXPECT_THAT(page, HasSubstr("nonlinear in blue with its 1-sigma band"));
  // Each route's start marked and named on the convergence chart.
  EXPECT_THAT(page, HasSubstr("<text>W1</text>"));
  EXPECT_THAT(page, HasSubstr("Dotted lines mark where each route begins"));
  // The held-out routes on a map of their own beside the solve routes'.
  EXPECT_THAT(page, HasSubstr("plan view of the held-out routes"));
  EXPECT_THAT(page, HasSubstr("plan view: the aircraft at each sighting"));
  EXPECT_THAT(page, HasSubstr(" m of error"));  // the arrows' scale bar
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

TEST(Prior, ALabPriorOrAnEarlierCalibrationIsApplied_AndTheFileSaysWhatCameFromIt) {
  TempDir dir;
  const std::string lab = dir.Write("lab.yaml",
                                    "format: eocal-prior/1\n"
                                    "mean: { pos_pitch: -0.2, gimbal_pitch: 0.1 }\n"
                                    "std: { pos_pitch: 0.0001, gimbal_pitch: 0.0001 }\n");
  const auto r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                           "--prior", lab, "-o", dir / "c.yaml"});
  ASSERT_THAT(r, testing::Succeeded());
  const YAML::Node file = YAML::LoadFile(dir / "c.yaml");
  const YAML::Node pitch = file["priors"]["terms"]["pos_pitch"];
  EXPECT_EQ(pitch["prior"].as<std::string>(), "file");
  EXPECT_DOUBLE_EQ(pitch["prior_mean"].as<double>(), -0.2);
  // A prior 100x tighter than the flight: it sets the estimate and the std.
  EXPECT_NEAR(pitch["posterior"].as<double>(), -0.2, 3e-4);
  EXPECT_GT(pitch["prior_share"].as<double>(), 0.99);
  EXPECT_EQ(file["priors"]["terms"]["pos_yaw"]["prior"].as<std::string>(), "default");
  EXPECT_LT(file["priors"]["terms"]["pos_roll"]["prior_share"].as<double>(), 1e-3);
  EXPECT_EQ(file["priors"]["source"].as<std::string>(), lab);
  EXPECT_TRUE(file["inputs"]["prior"]["sha256"]);
  EXPECT_THAT(r.out, HasSubstr("the std of pos_pitch is set by its prior (" + lab + ")"));

  // The calibration just written as the prior of the next: its estimate,
  // std and correlation.
  const auto again = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                               "--prior", dir / "c.yaml", "-o", dir / "d.yaml"});
  ASSERT_THAT(again, testing::Succeeded());
  const YAML::Node next = YAML::LoadFile(dir / "d.yaml");
  EXPECT_EQ(next["priors"]["terms"]["pos_yaw"]["prior"].as<std::string>(), "file");
  EXPECT_DOUBLE_EQ(next["priors"]["terms"]["pos_yaw"]["prior_std"].as<double>(),
                   file["std"]["pos_yaw"].as<double>());
}

TEST(Prior, APriorThatIsNoGaussianOrNotAPriorIsBadInput) {
  TempDir dir;
  const std::string bad = dir.Write("bad.yaml",
                                    "format: eocal-prior/1\n"
                                    "mean: { pos_yaw: 0, gimbal_azimuth: 0, pos_roll: 0 }\n"
                                    "std: { pos_yaw: 0.1, gimbal_azimuth: 0.1, pos_roll: 0.1 }\n"
                                    "correlation: [[1, 0.9, -0.9], [0.9, 1, 0.9], [-0.9, 0.9, 1]]\n");
  const auto r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                           "--prior", bad, "-o", dir / "c.yaml"});
  EXPECT_THAT(r, testing::RefusedAsBadInput(bad + ":4:14: key 'correlation': not positive definite"));
  const auto noise = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                               "--prior", eocal::testing::ExamplePath("noise_modern.yaml"), "-o",
                               dir / "c.yaml"});
  EXPECT_THAT(noise, testing::RefusedAsBadInput("--prior takes a prior or calibration file"));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// Case 9 of the verdicts: a report of 44k sightings was 113 MB, which a
// browser could not render. The modern flight flown 25 times as densely
// (14,750 sightings): every chart draws an even subsample and says so,
// and the page stays within a few MB (2.1 MB at 590 sightings; the
// charts' points are capped, so the page no longer grows with the flight).
TEST(ReportOfALargeFlight, DrawsASubsampleSaysSoAndStaysSmall) {
  TempDir dir;
  std::string scenario = ReadFile(eocal::testing::ExamplePath("modern_flight.yaml"));
  for (const std::string count : {"count: 40", "count: 60", "count: 50"}) {
    const std::string dense = "count: " + std::to_string(25 * std::stoi(count.substr(7)));
    for (std::size_t at; (at = scenario.find(count + ",")) != std::string::npos;) scenario.replace(at, count.size(), dense);
  }
  const std::string path = dir.Write("dense.yaml", scenario);
  ASSERT_THAT(RunEocal({"simulate", path, "-o", dir / "f"}), testing::Succeeded());
  const auto r = RunEocal({"report", "--measurements", dir / "f/measurements.csv", "--control-points",
                           dir / "f/control_points.csv", "--noise", eocal::testing::ExamplePath("noise_modern.yaml"),
                           "--holdout-routes", "V1,V2", "--estimate", "auto", "-o", dir / "report.html"});
  ASSERT_THAT(r, testing::Succeeded());
  const std::string page = ReadFile(dir / "report.html");
  EXPECT_LT(page.size(), 4u << 20);
  EXPECT_THAT(page, HasSubstr("th of the 11000 sightings is drawn"));  // the solve set's signed residuals
  EXPECT_THAT(page, HasSubstr("Every outlier is drawn."));
  EXPECT_THAT(page, HasSubstr("Did it work?"));
}

}  // namespace
}  // namespace eocal
