// Control points surveyed with sigma_m > 0 are adjusted by the bundle: a
// survey error is common to every sighting of its point and does not
// average out, so the reported std must carry it. Today's noise (where the
// survey, not the instruments, limits the angles), a fresh survey error per
// trial: the estimate's spread is what its covariance says.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/checks/chi_square.h"
#include "eocal/calib/simulate/monte_carlo.h"
#include "eocal/io/scenario_file.h"
#include "testing/examples.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

struct Trial {
  Eigen::VectorXd error;  // estimate - truth over the five angles (rad)
  Eigen::MatrixXd covariance;
  Eigen::VectorXd linear_error;  // the paper's estimate, its sandwich covariance
  Eigen::MatrixXd linear_covariance;
  std::vector<AdjustedTarget> adjusted;
  Eigen::Vector3d survey_error;
};

class SurveyUncertainty : public ::testing::Test {
 protected:
  // The surveyed coordinates are the truth plus a draw of N(0, sigma^2 I) in
  // east-north-up; the sightings are of the true point.
  static Trial RunTrial(double sigma_m, int trial) {
    const Target truth_point = testing::PaperSimulationPoint();
    const geo::EnuFrame frame(truth_point.position);
    std::mt19937_64 rng(1000 + trial);
    std::normal_distribution<double> n01;
    const Eigen::Vector3d survey_error(sigma_m * n01(rng), sigma_m * n01(rng), sigma_m * n01(rng));
    CalibrationProblem problem = testing::MakeProblem(truth_point, testing::WellPosedPoses(frame, 30),
                                                      testing::PaperTable1Errors(), testing::ModernNoise(),
                                                      7000 + trial);
    problem.targets[0].position = geo::GeodeticFromEcef(frame.EcefFromEnu(survey_error));
    problem.targets[0].sigma_m = sigma_m;
    CalibrateOptions options;
    options.noise = testing::ModernNoise();
    options.check_model = false;
    const CalibrationResult r = Calibrate(problem, options);
    const EstimateReport& e = *r.nonlinear;
    Trial t;
    t.error = e.layout.Gather(e.values) - e.layout.Gather(testing::PaperTable1Errors());
    t.covariance = e.covariance;
    t.linear_error = r.linear->layout.Gather(r.linear->values) - e.layout.Gather(testing::PaperTable1Errors());
    t.linear_covariance = r.linear->covariance;
    t.adjusted = r.nonlinear_summary->adjusted_targets;
    t.survey_error = survey_error;
    return t;
  }
};

TEST_F(SurveyUncertainty, WithTwoMetreSurveysTheReportedStdIsTheSpreadAndMahalanobisIsFive) {
  // 100 trials: the sample std's relative error is 1/sqrt(2 x 99) = 7 %, so
  // 30 % is four of its sigmas; the mean of chi-square(5) has a standard
  // error of sqrt(10 / 100) = 0.32, and [3.5, 7.5] is +/- 4.7 of them.
  constexpr int kTrials = 100;
  std::vector<Trial> trials;
  for (int t = 0; t < kTrials; ++t) trials.push_back(RunTrial(2.0, t));
  const int k = static_cast<int>(trials[0].error.size());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(k), reported_variance = Eigen::VectorXd::Zero(k);
  double mahalanobis = 0;
  for (const Trial& t : trials) {
    mean += t.error / kTrials;
    reported_variance += t.covariance.diagonal() / kTrials;
    mahalanobis += t.error.dot(t.covariance.ldlt().solve(t.error)) / kTrials;
  }
  for (int i = 0; i < k; ++i) {
    double spread = 0;
    for (const Trial& t : trials) spread += std::pow(t.error[i] - mean[i], 2) / (kTrials - 1);
    const double ratio = std::sqrt(spread / reported_variance[i]);
    EXPECT_GT(ratio, 0.7) << geo::KeyOf(geo::kPaperAngles[i]);
    EXPECT_LT(ratio, 1.3) << geo::KeyOf(geo::kPaperAngles[i]) << ": empirical std / reported std";
  }
  EXPECT_GT(mahalanobis, 3.5);
  EXPECT_LT(mahalanobis, 7.5);

  // The paper's linear estimate: its sandwich adds the survey error once per
  // point (common to the point's sightings), so its std is honest too.
  Eigen::VectorXd linear_mean = Eigen::VectorXd::Zero(k), linear_reported = Eigen::VectorXd::Zero(k);
  for (const Trial& t : trials) {
    linear_mean += t.linear_error / kTrials;
    linear_reported += t.linear_covariance.diagonal() / kTrials;
  }
  for (int i = 0; i < k; ++i) {
    double spread = 0;
    for (const Trial& t : trials) spread += std::pow(t.linear_error[i] - linear_mean[i], 2) / (kTrials - 1);
    const double ratio = std::sqrt(spread / linear_reported[i]);
    EXPECT_GT(ratio, 0.7) << "linear " << geo::KeyOf(geo::kPaperAngles[i]);
    EXPECT_LT(ratio, 1.3) << "linear " << geo::KeyOf(geo::kPaperAngles[i]) << ": empirical std / reported std";
  }
}

TEST_F(SurveyUncertainty, TheAdjustedPointsShiftIsTheSurveyErrorWithinItsStd) {
  // The flight locates the point relative to the angles, which it does not
  // know better than the survey allows: the shift estimates minus the survey
  // error (the point moves back toward the truth), z = (shift + e) / std ~ N(0, 1).
  constexpr int kTrials = 50;
  double z2 = 0;
  int n = 0;
  for (int t = 0; t < kTrials; ++t) {
    const Trial trial = RunTrial(2.0, t);
    ASSERT_EQ(trial.adjusted.size(), 1u);
    const AdjustedTarget& a = trial.adjusted[0];
    for (int axis = 0; axis < 3; ++axis) {
      const double std = std::sqrt(a.covariance_enu_m2(axis, axis));
      ASSERT_GT(std, 0);
      ASSERT_LE(std, 2.0 * (1 + 1e-9)) << "the survey alone places it to 2 m";
      z2 += std::pow((a.shift_enu_m[axis] + trial.survey_error[axis]) / std, 2);
      ++n;
    }
  }
  // Mean of z^2 over 150 draws: 1 +/- sqrt(2 / 150) = 0.12; [0.6, 1.4] is 3.4 of those.
  EXPECT_GT(z2 / n, 0.6);
  EXPECT_LT(z2 / n, 1.4);
}

TEST_F(SurveyUncertainty, AnExactlySurveyedPointIsNotAdjusted) {
  const Trial t = RunTrial(0.0, 0);
  EXPECT_TRUE(t.adjusted.empty());
}

}  // namespace
}  // namespace eocal::calib

namespace eocal::calib {
namespace {

TEST(SurveyUncertaintyMonteCarlo, EveryTrialDrawsItsSurveyAndTheReported95RegionHolds95Percent) {
  // The paper's flight at today's noise, its four points surveyed to 2 m:
  // each trial draws fresh survey errors (AddMeasurementNoise), and the
  // Huber estimate's reported covariance is judged by its coverage. 300
  // trials: the coverage's standard error is sqrt(0.95 x 0.05 / 300) = 1.3 %,
  // so +/- 4.5 % is 3.5 of them; the mean Mahalanobis^2 of 5 terms has a
  // standard error of sqrt(10 / 300) = 0.18, and +/- 0.8 is 4.4 of them.
  geo::Scenario scenario = io::ReadScenarioFile(eocal::testing::ExamplePath("paper_flight.yaml"));
  scenario.noise = testing::ModernNoise();
  for (geo::ScenarioPoint& p : scenario.control_points) p.sigma_m = 2.0;
  MonteCarloOptions options;
  options.trials = 300;
  options.seed = 5;
  options.convergence_points = 0;
  const MonteCarloSummary summary = RunMonteCarlo(scenario, options);
  EXPECT_NEAR(summary.huber_reported.coverage_95, 0.95, 0.045);
  EXPECT_NEAR(summary.huber_reported.mean_mahalanobis2, 5.0, 0.8);
}

}  // namespace
}  // namespace eocal::calib
