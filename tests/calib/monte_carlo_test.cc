#include "eocal/calib/simulate/monte_carlo.h"

#include <gtest/gtest.h>

#include "eocal/calib/simulate/flight_plan.h"
#include "eocal/io/scenario_file.h"
#include "testing/examples.h"

namespace eocal::calib {
namespace {

const std::string kExamples = eocal::testing::ExamplePath("");

class PaperFlightMonteCarlo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new geo::Scenario(io::ReadScenarioFile(kExamples + "paper_flight.yaml"));
    MonteCarloOptions options;
    options.trials = 200;
    options.seed = scenario_->seed;
    summary_ = new MonteCarloSummary(RunMonteCarlo(*scenario_, options));
  }
  static void TearDownTestSuite() {
    delete summary_;
    delete scenario_;
  }
  static geo::Scenario* scenario_;
  static MonteCarloSummary* summary_;
};
geo::Scenario* PaperFlightMonteCarlo::scenario_ = nullptr;
MonteCarloSummary* PaperFlightMonteCarlo::summary_ = nullptr;

TEST_F(PaperFlightMonteCarlo, NonlinearRmseIsWithinFifteenPercentOfTheCramerRaoBound) {
  // The RMSE of 200 trials has a relative standard error of 1/sqrt(400) = 5 %.
  const MonteCarloSummary& m = *summary_;
  EXPECT_EQ(m.solve_sightings, 260u);
  EXPECT_EQ(m.nonlinear.failures, 0);
  for (int k = 0; k < m.layout.size(); ++k) {
    EXPECT_NEAR(m.nonlinear.rmse[k] / m.crlb_std[k], 1.0, 0.15) << geo::KeyOf(m.layout.term(k));
  }
}

TEST_F(PaperFlightMonteCarlo, PlansPredictedStdIsTheMonteCarlosCramerRaoBound) {
  // One computation (the Fisher information of the noise-free solve set at
  // the truth): the bound the RMSE is held to above, to rounding.
  const PlanSummary plan = PlanFlight(*scenario_, scenario_->seed);
  ASSERT_EQ(plan.layout.size(), summary_->layout.size());
  for (int k = 0; k < plan.layout.size(); ++k) {
    EXPECT_NEAR(plan.predicted_std[k], summary_->crlb_std[k], 1e-12 * summary_->crlb_std[k])
        << geo::KeyOf(plan.layout.term(k));
  }
  // The level lines leave pos_yaw and gimbal_azimuth poorly separated, and plan says so.
  ASSERT_EQ(plan.observability.weak_directions.size(), 1u);
  EXPECT_FALSE(plan.hints.empty());
}

TEST_F(PaperFlightMonteCarlo, CorrectionReducesTheValidationErrorAndConvergenceImproves) {
  const MonteCarloSummary& m = *summary_;
  EXPECT_EQ(m.validate_sightings, 450u);
  EXPECT_LT(m.after_nonlinear_huber.rms_m, m.before.rms_m);
  EXPECT_LT(m.after_nonlinear_huber.mean_m, 0.5 * m.before.mean_m);
  ASSERT_EQ(m.convergence_sightings.back(), 260u);
  for (int k = 0; k < m.layout.size(); ++k) {
    EXPECT_LT(m.convergence_rmse.back()[k], m.convergence_rmse.front()[k]);
  }
}

TEST(MonteCarlo, WithAFifthOfTheRangesShortTheHuberTrialsHoldTheBoundAndThePlainOnesDoNot) {
  // The paper's flight with a fifth of the ranges 200-800 m short. The
  // Huber trials (with their iterated rejection) lose only the outliers'
  // information: RMSE within 1 / sqrt(0.8) = 1.12 of the clean bound, plus
  // 3 sampling errors of 100 trials' RMSE (7 % each): 1.35. The plain
  // trials are pulled by the short ranges, 4 times the bound on pos_yaw and
  // gimbal_azimuth (measured): beyond 3 on some angle, or the test would
  // say nothing. Huber trials run with no loss fail the first bound.
  geo::Scenario s = io::ReadScenarioFile(kExamples + "paper_flight.yaml");
  s.outliers.fraction = 0.2;
  MonteCarloOptions options;
  options.trials = 100;
  options.seed = s.seed;
  const MonteCarloSummary m = RunMonteCarlo(s, options);
  double worst_plain = 0;
  for (int k = 0; k < m.layout.size(); ++k) {
    EXPECT_LT(m.nonlinear_huber.rmse[k], 1.35 * m.crlb_std[k]) << geo::KeyOf(m.layout.term(k));
    worst_plain = std::max(worst_plain, m.nonlinear.rmse[k] / m.crlb_std[k]);
  }
  EXPECT_GT(worst_plain, 3.0);
}

TEST(MonteCarlo, ResultsDoNotDependOnTheNumberOfThreads) {
  const geo::Scenario s = io::ReadScenarioFile(kExamples + "paper_simulation.yaml");
  MonteCarloOptions one;
  one.trials = 12;
  one.threads = 1;
  MonteCarloOptions three = one;
  three.threads = 3;
  const MonteCarloSummary a = RunMonteCarlo(s, one), b = RunMonteCarlo(s, three);
  EXPECT_EQ(a.nonlinear.rmse, b.nonlinear.rmse);
  EXPECT_EQ(a.linear->bias, b.linear->bias);
  EXPECT_EQ(a.after_nonlinear_huber.rms_m, b.after_nonlinear_huber.rms_m);
}

}  // namespace
}  // namespace eocal::calib
