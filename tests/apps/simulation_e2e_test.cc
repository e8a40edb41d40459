// eocal simulate, montecarlo and plan, end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "eocal/io/calibration_file.h"
#include "eocal/io/truth_file.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunEocal;
using testing::TempDir;

const std::string kExamples = eocal::testing::ExamplePath("");
const char* kFiles[] = {"measurements.csv", "control_points.csv", "truth.yaml"};

TEST(SimulateEndToEnd, TheSameSeedGivesIdenticalFilesAndAnotherSeedDoesNot) {
  TempDir dir;
  for (const char* run : {"a", "b"}) {
    const auto r = RunEocal({"simulate", kExamples + "paper_flight.yaml", "-o", dir / run, "--seed", "7"});
    ASSERT_THAT(r, testing::Succeeded());
  }
  ASSERT_THAT(RunEocal({"simulate", kExamples + "paper_flight.yaml", "-o", dir / "c", "--seed", "8"}), testing::Succeeded());
  for (const char* f : kFiles) {
    const std::string a = ReadFile(dir / "a/" + f);
    ASSERT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, ReadFile(dir / "b/" + f)) << f;
  }
  EXPECT_NE(ReadFile(dir / "a/measurements.csv"), ReadFile(dir / "c/measurements.csv"));
}

TEST(SimulateEndToEnd, CalibratingASimulatedFlightRecoversTheTruthWithinThreeSigma) {
  TempDir dir;
  const auto s = RunEocal({"simulate", kExamples + "paper_simulation.yaml", "-o", dir.path()});
  ASSERT_THAT(s, testing::Succeeded());
  EXPECT_THAT(s.out, HasSubstr("simulated 512 sightings"));
  const auto c = RunEocal({"calibrate", "--measurements", dir / "measurements.csv", "--control-points",
                           dir / "control_points.csv", "--holdout-routes", "VN,VS,VE,VW,VOR,VOL",
                           "-o", dir / "cal.yaml"});
  ASSERT_THAT(c, testing::Succeeded());
  EXPECT_THAT(c.out, HasSubstr("256 sightings solved, 256 held out"));
  const geo::SensorVector truth = io::ReadTruthFile(dir / "truth.yaml");
  for (const char* method : {"nonlinear", "linear"}) {
    const io::CalibrationFile cal = io::ReadCalibrationFile(dir / "cal.yaml");
    const YAML::Node yaml = YAML::LoadFile(dir / "cal.yaml");
    for (const geo::Term t : geo::kPaperAngles) {
      const std::string key(geo::KeyOf(t));
      const double estimate = std::string(method) == "nonlinear"
                                  ? geo::At(cal.values, t)
                                  : yaml["linear"]["parameters_deg"][key].as<double>() * geo::kRadPerDeg;
      const double sigma = std::string(method) == "nonlinear"
                               ? geo::At(*cal.std, t)
                               : yaml["linear"]["std_deg"][key].as<double>() * geo::kRadPerDeg;
      EXPECT_LT(std::abs(estimate - geo::At(truth, t)), 3 * sigma) << method << " " << key;
    }
  }
}

TEST(SimulateEndToEnd, OutlierModelRangesAreListedByTheRobustCalibration) {
  TempDir dir;
  std::string scenario = ReadFile(kExamples + "paper_simulation.yaml");
  scenario += "outliers: { fraction: 0.1, shortfall_min_m: 200, shortfall_max_m: 800 }\n";
  const std::string path = dir.Write("s.yaml", scenario);
  const auto s = RunEocal({"simulate", path, "-o", dir / "sim"});
  ASSERT_THAT(s, testing::Succeeded());
  EXPECT_THAT(s.out, HasSubstr("ranges were replaced by a nearer return"));
  const auto c = RunEocal({"calibrate", "--measurements", dir / "sim/measurements.csv",
                           "--control-points", dir / "sim/control_points.csv", "-o", dir / "cal.yaml"});
  ASSERT_THAT(c, testing::Succeeded());
  const YAML::Node truth = YAML::LoadFile(dir / "sim/truth.yaml");
  std::set<std::size_t> injected;
  for (const YAML::Node& line : truth["outliers"]["lines"]) injected.insert(line.as<std::size_t>());
  ASSERT_GT(injected.size(), 20u);
  std::size_t found = 0;
  for (const io::CalibrationOutlier& o : io::ReadCalibrationFile(dir / "cal.yaml").outliers) {
    found += injected.count(o.line);
  }
  EXPECT_GE(found, 0.9 * injected.size());
}

TEST(MonteCarloEndToEnd, JsonHoldsTheContractsKeys) {
  TempDir dir;
  const auto r = RunEocal({"montecarlo", kExamples + "paper_simulation.yaml", "--trials", "20",
                           "--json", dir / "mc.json"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_EQ(r.err, "") << "no progress bar when standard error is not a terminal";
  EXPECT_THAT(r.out, HasSubstr("sqrt(CRLB)"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "mc.json"));
  EXPECT_EQ(j["trials"], 20);
  for (const geo::Term t : geo::kPaperAngles) {
    const std::string key(geo::KeyOf(t));
    EXPECT_GT(j["crlb_std_deg"][key].get<double>(), 0) << key;
    for (const char* estimator : {"linear", "nonlinear", "nonlinear_huber"}) {
      for (const char* stat : {"rmse_deg", "bias_deg", "std_deg"}) {
        EXPECT_TRUE(j["estimators"][estimator][stat][key].is_number()) << estimator << stat << key;
      }
    }
  }
}

TEST(PlanEndToEnd, JsonHoldsPredictedStdCorrelationAndWarnings) {
  TempDir dir;
  const auto r = RunEocal({"plan", kExamples + "paper_flight.yaml", "--json", dir / "plan.json"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("hint:"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "plan.json"));
  for (const geo::Term t : geo::kPaperAngles) {
    EXPECT_GT(j["predicted_std_deg"][std::string(geo::KeyOf(t))].get<double>(), 0);
  }
  ASSERT_EQ(j["correlation"].size(), 5u);
  EXPECT_EQ(j["correlation"][0].size(), 5u);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_THAT(j["warnings"][0].get<std::string>(), HasSubstr("pos_yaw and gimbal_azimuth"));
  // The CE90 the planned calibration gives at 2, 5 and 10 km: growing with
  // range, the calibration's part below the whole, and for angles alone in
  // proportion to the range (a small-angle error moves the target by range x
  // angle: 10 km over 2 km is 5, within a few percent for the Earth's
  // curvature and the heights).
  const nlohmann::json& predicted = j["predicted_target_error"];
  ASSERT_EQ(predicted.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LE(predicted[k]["calibration_ce90_m"].get<double>(), predicted[k]["ce90_m"].get<double>());
    if (k > 0) {
      EXPECT_GT(predicted[k]["ce90_m"].get<double>(), predicted[k - 1]["ce90_m"].get<double>());
    }
  }
  EXPECT_EQ(predicted[2]["range_m"].get<double>(), 10000);
  EXPECT_NEAR(predicted[2]["calibration_ce90_m"].get<double>() / predicted[0]["calibration_ce90_m"].get<double>(), 5.0,
              0.15);
}

TEST(SimulationEndToEnd, ABadScenarioIsExitTwoNamingWhere) {
  TempDir dir;
  const std::string path = dir.Write("s.yaml", "format: eocal-scenario/1\nname: [x\n");
  for (const char* command : {"simulate", "plan", "montecarlo"}) {
    std::vector<std::string> args = {command, path};
    if (std::string(command) == "simulate") args.insert(args.end(), {"-o", dir / "out"});
    if (std::string(command) == "montecarlo") args.insert(args.end(), {"--trials", "2"});
    const auto r = RunEocal(args);
    EXPECT_THAT(r, testing::ExitedWith(2)) << command;
    EXPECT_THAT(r.err, HasSubstr(path + ":3:1: not valid YAML")) << command;
  }
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

const std::string kModern = eocal::testing::ExamplePath("modern_flight.yaml");
const std::string kModernNoise = eocal::testing::ExamplePath("noise_modern.yaml");
const std::string kModernTerms =
    "pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,range_bias_m,lever_arm_x_m,lever_arm_z_m,time_offset_s";

TEST(ModernFlightEndToEnd, SimulatedWithMotionColumnsAndCalibratedAutomaticallyToItsTruth) {
  TempDir dir;
  const auto s = RunEocal({"simulate", kModern, "-o", dir / "sim"});
  ASSERT_THAT(s, testing::Succeeded());
  EXPECT_THAT(ReadFile(dir / "sim/measurements.csv"), HasSubstr(",vel_north_mps,vel_east_mps,vel_down_mps,"
                                                                "roll_rate_dps,pitch_rate_dps,yaw_rate_dps\n"));
  const geo::SensorVector truth = io::ReadTruthFile(dir / "sim/truth.yaml");
  EXPECT_EQ(geo::At(truth, geo::Term::kTimeOffset), 0.045);
  const std::vector<std::string> base = {"calibrate", "--measurements", dir / "sim/measurements.csv",
                                         "--control-points", dir / "sim/control_points.csv", "--holdout-routes",
                                         "V1,V2", "--noise", kModernNoise};
  auto calibrate = [&](const std::vector<std::string>& extra, const std::string& out) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"-o", out});
    return RunEocal(args);
  };
  const auto five = calibrate({"--write-failed"}, dir / "five.yaml");
  ASSERT_THAT(five, testing::ExitedWith(1));
  EXPECT_THAT(five.out, HasSubstr("is a model failure, not outliers"));
  EXPECT_THAT(five.out, HasSubstr("the model is missing a term (every sighting, plain loss): range_bias_m"));
  EXPECT_TRUE(YAML::LoadFile(dir / "five.yaml")["model_check_all_sightings"]["terms"]["time_offset_s"]["flagged"].as<bool>());

  const auto automatic = calibrate({"--estimate", "auto"}, dir / "auto.yaml");
  ASSERT_THAT(automatic, testing::Succeeded());
  EXPECT_THAT(automatic.out, HasSubstr("--estimate auto (3-D RMS after each step, held-out routes):"));
  const io::CalibrationFile cal = io::ReadCalibrationFile(dir / "auto.yaml");
  EXPECT_EQ(cal.estimated.size(), 9u);
  for (const geo::Term t : cal.estimated) {
    EXPECT_LT(std::abs(geo::At(cal.values, t) - geo::At(truth, t)), 3.5 * geo::At(*cal.std, t)) << geo::KeyOf(t);
  }
  const YAML::Node path = YAML::LoadFile(dir / "auto.yaml")["auto_estimate"]["path"];
  ASSERT_EQ(path.size(), 5u);
  EXPECT_LT(path[4]["holdout_rms_m"].as<double>(), 0.4 * path[0]["holdout_rms_m"].as<double>());
  EXPECT_EQ(YAML::LoadFile(dir / "auto.yaml")["options"]["estimate"].as<std::string>(), "auto");

  // Geo-located with it, on the held-out routes: near the noise.
  const auto v = RunEocal({"validate", "--measurements", dir / "sim/measurements.csv", "--control-points",
                           dir / "sim/control_points.csv", "--calibration", dir / "auto.yaml", "--json",
                           dir / "v.json"});
  ASSERT_THAT(v, testing::Succeeded());
}

TEST(ModernFlightEndToEnd, PlanAndMonteCarloWorkForAnyEstimatedSet) {
  TempDir dir;
  const auto plan = RunEocal({"plan", kModern, "--estimate", kModernTerms, "--json", dir / "plan.json"});
  ASSERT_THAT(plan, testing::Succeeded());
  const nlohmann::json p = nlohmann::json::parse(ReadFile(dir / "plan.json"));
  EXPECT_EQ(p["estimated"].size(), 9u);
  EXPECT_EQ(p["correlation"].size(), 9u);
  EXPECT_GT(p["predicted_std"]["time_offset_s"].get<double>(), 0);
  EXPECT_LT(p["predicted_std"]["time_offset_s"].get<double>(), 0.005) << "determined: below its characteristic size";
  const auto mc = RunEocal({"montecarlo", kModern, "--trials", "8", "--estimate", kModernTerms, "--json", dir / "mc.json"});
  ASSERT_THAT(mc, testing::Succeeded());
  const nlohmann::json m = nlohmann::json::parse(ReadFile(dir / "mc.json"));
  EXPECT_GT(m["crlb_std"]["range_bias_m"].get<double>(), 0);
  EXPECT_TRUE(m["estimators"]["nonlinear_huber"]["rmse"]["lever_arm_z_m"].is_number());
  EXPECT_FALSE(m["estimators"].contains("linear")) << "the paper's linear method estimates only the five angles";
  EXPECT_GT(m["crlb_std_deg"]["pos_yaw"].get<double>(), 0);
  const auto bad = RunEocal({"plan", kModern, "--estimate", "range_bias"});
  EXPECT_THAT(bad, testing::ExitedWith(2));
}

}  // namespace
}  // namespace eocal
