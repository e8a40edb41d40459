// eocal compare through the program (docs/command_line.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::RunEocal;
using testing::TempDir;

const std::string kFlight = eocal::testing::ExamplePath("flight");

class CompareFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const auto& [name, extra] : {std::pair{"five.yaml", ""}, std::pair{"bias.yaml", "range_bias_m"}}) {
      std::vector<std::string> args = {"calibrate", "--measurements", kFlight + "/measurements.csv",
                                       "--control-points", kFlight + "/control_points.csv", "-o", dir_ / name};
      if (*extra) args.insert(args.end(), {"--estimate", extra, "--write-failed"});
      // The range bias alone on a flight of mounting errors is a model
      // failure: written on request, compared on request.
      ASSERT_THAT(RunEocal(args), testing::ExitedWith(*extra ? 1 : 0)) << name;
    }
  }
  TempDir dir_;
};

TEST_F(CompareFiles, ACalibrationAgainstItselfDiffersByNothingAndTheJsonSaysSo) {
  const auto r = RunEocal({"compare", dir_ / "five.yaml", dir_ / "five.yaml", "--json", dir_ / "c.json"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("no difference beyond their uncertainty"));
  std::ifstream in(dir_ / "c.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["dof"], 5);
  EXPECT_EQ(j["keys"].size(), 5u);
  EXPECT_DOUBLE_EQ(j["chi2"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["p_value"].get<double>(), 1.0);
  EXPECT_FALSE(j["significant"].get<bool>());
  EXPECT_DOUBLE_EQ(j["target_shift_m"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["difference"]["pos_yaw"].get<double>(), 0.0);
  EXPECT_GT(j["std"]["pos_yaw"].get<double>(), 0.0);
}

// A term one calibration estimates and the other holds is named with its
// value, not dropped silently: it is outside the chi-square (one side has
// no covariance of it) but in the target shift.
TEST_F(CompareFiles, ATermOnlyOneEstimatesIsNamedBesideTheCommonOnes) {
  std::vector<std::string> args = {"calibrate", "--measurements", kFlight + "/measurements.csv", "--control-points",
                                   kFlight + "/control_points.csv", "-o", dir_ / "six.yaml", "--estimate",
                                   "pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,range_bias_m"};
  ASSERT_THAT(RunEocal(args), testing::Succeeded());
  const auto r = RunEocal({"compare", dir_ / "five.yaml", dir_ / "six.yaml", "--json", dir_ / "c.json"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("over the 5 terms both estimate"));
  EXPECT_THAT(r.out, HasSubstr("estimated in one only, so not in the chi-square"));
  EXPECT_THAT(r.out, HasSubstr(" B: range_bias_m "));
  std::ifstream in(dir_ / "c.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["only_in_a"], "");
  EXPECT_THAT(j["only_in_b"].get<std::string>(), HasSubstr("range_bias_m"));
}

TEST_F(CompareFiles, FilesThatShareNoEstimatedKeyOrHaveNoStdAreBadInput) {
  const auto refused = RunEocal({"compare", dir_ / "five.yaml", dir_ / "bias.yaml"});
  EXPECT_THAT(refused, testing::ExitedWith(1));
  EXPECT_THAT(refused.err, HasSubstr("bias.yaml: the calibration's status is 'model failure'"));
  const auto r = RunEocal({"compare", dir_ / "five.yaml", dir_ / "bias.yaml", "--accept-status", "failed"});
  EXPECT_THAT(r, testing::RefusedAsBadInput("they share no estimated key"));
  const auto no_std = RunEocal({"compare", kFlight + "/calibration_truth.yaml", dir_ / "five.yaml"});
  EXPECT_THAT(no_std, testing::RefusedAsBadInput("has no std of its estimate"));
}

}  // namespace
}  // namespace eocal
