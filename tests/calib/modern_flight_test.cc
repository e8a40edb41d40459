// examples/modern_flight.yaml at today's instrument noise, its extra terms
// estimated: every term efficient and every reported std honest.
#include <gtest/gtest.h>

#include "eocal/calib/simulate/monte_carlo.h"
#include "eocal/io/scenario_file.h"
#include "testing/examples.h"

namespace eocal::calib {
namespace {

const std::string kExamples = eocal::testing::ExamplePath("");

class ModernFlightMonteCarlo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new geo::Scenario(io::ReadScenarioFile(kExamples + "modern_flight.yaml"));
    MonteCarloOptions options;
    options.trials = 200;
    options.seed = scenario_->seed;
    // What the flight holds: the five angles, the range bias, the lever
    // arm's x and z and the latency.
    std::vector<geo::Term> free(geo::kPaperAngles.begin(), geo::kPaperAngles.end());
    for (const geo::Term t : {geo::Term::kRangeBias, geo::Term::kLeverArmX, geo::Term::kLeverArmZ,
                              geo::Term::kTimeOffset}) {
      free.push_back(t);
    }
    options.sensor.free = ParameterLayout(free);
    summary_ = new MonteCarloSummary(RunMonteCarlo(*scenario_, options));
  }
  static void TearDownTestSuite() {
    delete summary_;
    delete scenario_;
  }
  static geo::Scenario* scenario_;
  static MonteCarloSummary* summary_;
};
geo::Scenario* ModernFlightMonteCarlo::scenario_ = nullptr;
MonteCarloSummary* ModernFlightMonteCarlo::summary_ = nullptr;

TEST_F(ModernFlightMonteCarlo, EveryTermsRmseIsWithinFifteenPercentOfTheCramerRaoBound) {
  // The RMSE of 200 trials has a relative standard error of 1/sqrt(400) = 5 %:
  // 15 % is three of those.
  const MonteCarloSummary& m = *summary_;
  ASSERT_EQ(m.layout.size(), 9);
  EXPECT_EQ(m.nonlinear_huber.failures, 0);
  for (int k = 0; k < m.layout.size(); ++k) {
    EXPECT_NEAR(m.nonlinear.rmse[k] / m.crlb_std[k], 1.0, 0.15) << geo::KeyOf(m.layout.term(k));
    EXPECT_NEAR(m.nonlinear_huber.rmse[k] / m.crlb_std[k], 1.0, 0.15) << geo::KeyOf(m.layout.term(k));
  }
}

TEST_F(ModernFlightMonteCarlo, TheReportedStdIsTheSpreadAndTheEstimateIsInItsRegion) {
  // The sample std of 200 trials: 1/sqrt(2 * 199) = 5 % relative standard
  // error, 20 % is four; the mean Mahalanobis^2 of 9 terms over 200 trials:
  // 9 +/- sqrt(2 * 9 / 200) = 9 +/- 0.3; the 95 % coverage: 0.95 +/- 0.015.
  const MonteCarloSummary& m = *summary_;
  for (int k = 0; k < m.layout.size(); ++k) {
    EXPECT_NEAR(m.huber_reported.mean_std[k] / m.nonlinear_huber.std[k], 1.0, 0.20) << geo::KeyOf(m.layout.term(k));
  }
  EXPECT_NEAR(m.huber_reported.mean_mahalanobis2, 9.0, 1.2);
  EXPECT_NEAR(m.huber_reported.coverage_95, 0.95, 0.05);
}

}  // namespace
}  // namespace eocal::calib
