// From a flight's raw logs to a calibration: `simulate --raw` writes the
// POS trajectory and the gimbal and laser events of examples/modern_flight,
// `sightings` joins them, and `calibrate` recovers every term of the truth
// from the joined file, the 45 ms latency included, each within the sigmas
// it reports.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "eocal/io/csv_reader.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::RunEocal;
using testing::TempDir;

const std::string kScenario = eocal::testing::ExamplePath("modern_flight.yaml");

// The terms modern_flight.yaml flies, and what `calibrate` is asked for:
// the paper's five angles first.
constexpr const char* kTerms[] = {"pos_yaw",       "pos_pitch",    "pos_roll",      "gimbal_azimuth", "gimbal_pitch",
                                  "time_offset_s", "range_bias_m", "lever_arm_x_m", "lever_arm_z_m"};

class RawLogs : public ::testing::Test {
 protected:
  // Flies the scenario with --raw into `folder` and joins its logs.
  void FlyAndJoin(const std::string& folder, const std::string& format) {
    const auto sim = RunEocal({"simulate", kScenario, "-o", dir_ / folder, "--raw", "--trajectory-format", format});
    ASSERT_THAT(sim, testing::Succeeded());
    ASSERT_THAT(sim.out, HasSubstr("raw logs: "));
    const std::string trajectory = dir_ / (folder + "/trajectory." + format);
    ASSERT_TRUE(std::filesystem::exists(trajectory));
    const auto join = RunEocal({"sightings", "--trajectory", trajectory, "--events", dir_ / (folder + "/events.csv"),
                                "-o", dir_ / (folder + "/joined.csv")});
    ASSERT_THAT(join, testing::Succeeded());
    // Every event is joined: each lies between two records, none in a gap.
    EXPECT_THAT(join.out, HasSubstr("joined 590 of 590 events"));
  }
  TempDir dir_;
};

TEST_F(RawLogs, TheJoinedSightingsCalibrateToTheTruthLatencyIncludedEachWithinFourReportedSigmas) {
  FlyAndJoin("csv", "csv");
  // The trajectory is the true state: only the gimbal and the laser are
  // noisy, and the noise file simulate writes says so.
  const std::string noise = dir_ / "csv/raw_noise.yaml";
  EXPECT_THAT(testing::ReadFile(noise), HasSubstr("gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5"));
  EXPECT_THAT(testing::ReadFile(noise), HasSubstr("roll_deg: 0,"));
  std::string estimate;
  for (const char* key : kTerms) estimate += std::string(estimate.empty() ? "" : ",") + key;
  const auto r = RunEocal({"calibrate", "--measurements", dir_ / "csv/joined.csv", "--control-points",
                           dir_ / "csv/control_points.csv", "--noise", noise, "--holdout-routes", "V1,V2",
                           "--estimate", estimate, "-o", dir_ / "c.yaml"});
  ASSERT_THAT(r, testing::Succeeded());
  const YAML::Node file = YAML::LoadFile(dir_ / "c.yaml");
  const YAML::Node truth = YAML::LoadFile(dir_ / "csv/truth.yaml");
  for (std::size_t k = 0; k < std::size(kTerms); ++k) {
    const char* key = kTerms[k];
    const bool angle = k < 5;  // the paper's five, in degrees
    const double estimated = (angle ? file["parameters_deg"] : file["terms"])[key].as<double>();
    const double sigma = (angle ? file["std_deg"] : file["std"])[key].as<double>();
    const double actual = (angle ? truth["parameters_deg"] : truth["terms"])[key].as<double>();
    ASSERT_GT(sigma, 0) << key;
    EXPECT_LT(std::abs(estimated - actual), 4 * sigma) << key << ": " << estimated << " against " << actual;
  }
  // The latency is determined, not merely allowed: 45 ms to a few ms.
  EXPECT_LT(file["std"]["time_offset_s"].as<double>(), 0.01);
}

TEST_F(RawLogs, AnSbetTrajectoryJoinsToTheSameSightingsAsTheCsvOne) {
  FlyAndJoin("csv", "csv");
  FlyAndJoin("sbet", "sbet");
  io::CsvReader a(dir_ / "csv/joined.csv"), b(dir_ / "sbet/joined.csv");
  const char* columns[] = {"time_s",   "lat_deg",       "lon_deg",      "height_m",     "roll_deg",
                           "pitch_deg", "yaw_deg",      "vel_north_mps", "vel_east_mps", "yaw_rate_dps"};
  int rows = 0;
  while (a.Next()) {
    ASSERT_TRUE(b.Next());
    ++rows;
    for (const char* c : columns) {
      const double x = a.Number(a.RequireColumn(c)), y = b.Number(b.RequireColumn(c));
      // Degrees in the CSV, radians in the SBET: the same numbers to a few
      // ulps of the conversions (1e-12 of a degree is 0.1 micrometre).
      const double tolerance = std::string(c) == "yaw_deg" ? 1e-9 : 1e-9 * std::max(1.0, std::abs(x));
      EXPECT_NEAR(x, y, tolerance) << c << " at row " << rows;
    }
  }
  EXPECT_FALSE(b.Next());
  EXPECT_EQ(rows, 590);
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// A scenario whose POS errors are correlated in time: the raw trajectory
// carries them and its smrmsg says how large; joined with --accuracy and
// calibrated with the noise simulate writes, the residual check finds
// nothing, where the same sightings with a white noise file are found out.
TEST(RawLogsCorrelated, TheTrajectoryCarriesThePosErrorsItsSmrmsgDescribesAndTheHonestSolveRaisesNoAlarm) {
  testing::TempDir dir;
  const auto sim = testing::RunEocal({"simulate", eocal::testing::ExamplePath("correlated_flight.yaml"), "-o",
                                      dir / "f", "--raw", "--trajectory-format", "sbet"});
  ASSERT_THAT(sim, testing::Succeeded());
  EXPECT_THAT(sim.out, HasSubstr("--accuracy " + (dir / "f/trajectory.smrmsg")));
  EXPECT_THAT(testing::ReadFile(dir / "f/raw_noise.yaml"), HasSubstr("format: eocal-noise/2"));
  const auto join = testing::RunEocal({"sightings", "--trajectory", dir / "f/trajectory.sbet", "--events",
                                       dir / "f/events.csv", "--accuracy", dir / "f/trajectory.smrmsg", "-o",
                                       dir / "f/joined.csv"});
  ASSERT_THAT(join, testing::Succeeded());
  EXPECT_THAT(testing::ReadFile(dir / "f/joined.csv"), HasSubstr(",sigma_north_m,sigma_east_m,sigma_down_m,"));
  const std::vector<std::string> inputs = {"calibrate", "--measurements", dir / "f/joined.csv", "--control-points",
                                           dir / "f/control_points.csv", "--holdout-routes", "V1,V2"};
  std::vector<std::string> honest = inputs, white = inputs;
  for (const std::string& a : {std::string("--noise"), dir / "f/raw_noise.yaml", std::string("-o"), dir / "h.yaml"}) {
    honest.push_back(a);
  }
  for (const std::string& a : {std::string("--noise"), eocal::testing::ExamplePath("noise_modern.yaml"),
                               std::string("-o"), dir / "w.yaml"}) {
    white.push_back(a);
  }
  const auto h = testing::RunEocal(honest);
  ASSERT_THAT(h, testing::Succeeded());
  EXPECT_THAT(h.out, ::testing::Not(HasSubstr("correlated in time")));
  const auto w = testing::RunEocal(white);
  ASSERT_THAT(w, testing::Succeeded());
  EXPECT_THAT(w.out, HasSubstr("correlated in time"));
  // The honest std is several times the white one's (the plan says 4x for pos_yaw).
  const double honest_std = YAML::LoadFile(dir / "h.yaml")["std_deg"]["pos_yaw"].as<double>();
  const double white_std = YAML::LoadFile(dir / "w.yaml")["std_deg"]["pos_yaw"].as<double>();
  EXPECT_GT(honest_std, 3 * white_std);
}

}  // namespace
}  // namespace eocal
