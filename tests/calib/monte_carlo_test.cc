#include "eocal/calib/monte_carlo.h"

#include <gtest/gtest.h>

#include "eocal/calib/flight_plan.h"
#include "eocal/io/scenario_file.h"

namespace eocal::calib {
namespace {

const std::string kExamples = std::string(EOCAL_SOURCE_DIR) + "/examples/";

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

TEST_F(PaperFlightMonteCarlo, PlansPredictedStdAgreesWithTheMonteCarloRmse) {
  const PlanSummary plan = PlanFlight(*scenario_, scenario_->seed);
  for (int k = 0; k < plan.layout.size(); ++k) {
    EXPECT_NEAR(summary_->nonlinear.rmse[k] / plan.predicted_std[k], 1.0, 0.20)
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
