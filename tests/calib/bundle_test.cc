// The one Ceres problem of a calibration: its covariance is the one
// ceres::Covariance computes, and reusing it across the outlier rounds gives
// what a problem built afresh from the kept sightings gives.
#include "eocal/calib/blocks/bundle.h"

#include <ceres/covariance.h>
#include <ceres/normal_prior.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "calib/synthetic.h"
#include "eocal/calib/estimators/nonlinear_estimator.h"

namespace eocal::calib {
namespace {

class BundleTest : public ::testing::Test {
 protected:
  Target cp_ = testing::PaperSimulationPoint();
  geo::EnuFrame frame_{cp_.position};
  geo::SensorVector truth_ = testing::PaperTable1Errors();
  geo::SightingNoise noise_;
  void ExpectTheSchurPathToAgreeWithADenseReference(bool b_is_tie);
};

TEST_F(BundleTest, CovarianceIsWhatCeresCovarianceComputesForTheSameProblem) {
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_, 10), truth_, noise_, 3);
  const std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(problem, noise_);
  const SensorConfig config;  // the five angles
  NonlinearOptions options;
  options.outlier_rejection_rounds = 0;
  const NonlinearSummary summary = EstimateNonlinear(problem, covariances, config, truth_, options);
  ASSERT_TRUE(summary.covariance_computed);

  // The same residuals, loss and prior in a problem of the test's own, at
  // the solution, through ceres::Covariance (dense SVD of the Jacobian).
  const std::shared_ptr<const PreparedObservations> prepared = PrepareObservations(problem, covariances);
  const SensorBlock sensor(config.free, config.values);
  Eigen::VectorXd at = config.free.Gather(summary.values);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem with_loss(problem_options);
  ceres::HuberLoss huber(options.loss_scale);
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    with_loss.AddResidualBlock(MakeObservationCost(*prepared, i, sensor, false), &huber, at.data());
  }
  const Eigen::VectorXd prior_sigma = options.default_prior_sizes * config.free.TypicalSizes();
  with_loss.AddResidualBlock(new ceres::NormalPrior(prior_sigma.cwiseInverse().asDiagonal(),
                                                    ceres::Vector::Zero(5)),
                             nullptr, at.data());
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{at.data(), at.data()}};
  ASSERT_TRUE(covariance.Compute(blocks, &with_loss));
  Eigen::Matrix<double, 5, 5, Eigen::RowMajor> expected;
  ASSERT_TRUE(covariance.GetCovarianceBlock(at.data(), at.data(), expected.data()));
  // Two factorisations of the same matrix: equal to rounding of the
  // condition number (~1e6 here, the yaw/azimuth pair) times 1e-16.
  EXPECT_LE((summary.covariance - Eigen::MatrixXd(expected)).norm(), 1e-8 * expected.norm());
}

// Two points sighted at today's noise (where the survey matters): A
// surveyed to 1.5 m, B surveyed to 0.4 m or (b_is_tie) a tie target with no
// survey, solved by the bundle (DENSE_SCHUR, the points' blocks eliminated)
// and, for reference, by a problem of the test's own holding every block
// densely (DENSE_QR), whose covariance ceres::Covariance computes over all
// of them (dense SVD).
void BundleTest::ExpectTheSchurPathToAgreeWithADenseReference(bool b_is_tie) {
  const geo::SightingNoise modern = testing::ModernNoise();
  Target a = cp_, b = cp_;
  a.id = "A", a.sigma_m = 1.5;
  b.id = "B", b.sigma_m = 0.4;
  b.kind = b_is_tie ? TargetKind::kTie : TargetKind::kControlPoint;
  b.position = geo::GeodeticFromEcef(frame_.EcefFromEnu({800, -600, 20}));
  CalibrationProblem problem = testing::MakeProblem(a, testing::WellPosedPoses(frame_, 8), truth_, modern, 11);
  const CalibrationProblem of_b =
      testing::MakeProblem(b, testing::WellPosedPoses(geo::EnuFrame(b.position), 8), truth_, modern, 12);
  problem.targets.push_back(b);
  for (Observation o : of_b.observations) {
    o.target = 1;
    problem.observations.push_back(o);
  }
  // The surveys are off by what the sigmas allow.
  problem.targets[0].position = geo::GeodeticFromEcef(frame_.EcefFromEnu({1.2, -0.9, 0.5}));
  const std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(problem, modern);
  const SensorConfig config;  // the five angles
  NonlinearOptions options;
  options.outlier_rejection_rounds = 0;
  const NonlinearSummary summary = EstimateNonlinear(problem, covariances, config, truth_, options);
  ASSERT_TRUE(summary.usable && summary.covariance_computed);
  ASSERT_EQ(summary.adjusted_targets.size(), 2u);

  const SensorBlock sensor(config.free, config.values);
  const std::shared_ptr<const PreparedObservations> prepared = PrepareObservations(problem, covariances);
  Eigen::VectorXd at = config.free.Gather(truth_);
  std::vector<Eigen::Vector3d> offsets(2, Eigen::Vector3d::Zero());
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem dense(problem_options);
  ceres::HuberLoss huber(options.loss_scale);
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const Observation& o = problem.observations[i];
    dense.AddResidualBlock(MakeObservationCost(*prepared, i, sensor, true), &huber, at.data(),
                           offsets[o.target].data());
  }
  for (int k = 0; k < (b_is_tie ? 1 : 2); ++k) {
    dense.AddResidualBlock(new ceres::NormalPrior(Eigen::Matrix3d::Identity() / problem.targets[k].sigma_m,
                                                  ceres::Vector::Zero(3)),
                           nullptr, offsets[k].data());
  }
  const Eigen::VectorXd prior_sigma = options.default_prior_sizes * config.free.TypicalSizes();
  dense.AddResidualBlock(new ceres::NormalPrior(prior_sigma.cwiseInverse().asDiagonal(), ceres::Vector::Zero(5)),
                         nullptr, at.data());
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.function_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-16;
  ceres::Solver::Summary solved;
  ceres::Solve(solver_options, &dense, &solved);
  ASSERT_TRUE(solved.IsSolutionUsable()) << solved.BriefReport();

  // The two solves agree to their stopping tolerances (the bundle's step
  // tolerance, 1e-8 relative): far inside 1e-4 of a sigma.
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(summary.values[k], at[k], 1e-4 * std::sqrt(summary.covariance(k, k))) << geo::kTerms[k].key;
  }
  for (int k = 0; k < 2; ++k) {
    EXPECT_LE((summary.adjusted_targets[k].shift_enu_m - offsets[k]).norm(),
              1e-4 * std::sqrt(summary.adjusted_targets[k].covariance_enu_m2.trace()))
        << problem.targets[k].id;
  }
  // At the bundle's solution, the reference's covariance over every block
  // against the bundle's from the reduced system: the same matrix, two
  // factorisations, equal to rounding times the condition number.
  const Eigen::VectorXd solution = config.free.Gather(summary.values);
  for (int k = 0; k < 5; ++k) at[k] = solution[k];  // in place: Ceres holds the block's address
  for (int k = 0; k < 2; ++k) offsets[k] = summary.adjusted_targets[k].shift_enu_m;
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {at.data(), at.data()}, {offsets[0].data(), offsets[0].data()}, {offsets[1].data(), offsets[1].data()}};
  ASSERT_TRUE(covariance.Compute(blocks, &dense));
  Eigen::Matrix<double, 5, 5, Eigen::RowMajor> expected;
  ASSERT_TRUE(covariance.GetCovarianceBlock(at.data(), at.data(), expected.data()));
  EXPECT_LE((summary.covariance - Eigen::MatrixXd(expected)).norm(), 1e-9 * expected.norm());
  for (int k = 0; k < 2; ++k) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> point;
    ASSERT_TRUE(covariance.GetCovarianceBlock(offsets[k].data(), offsets[k].data(), point.data()));
    EXPECT_LE((summary.adjusted_targets[k].covariance_enu_m2 - Eigen::Matrix3d(point)).norm(), 1e-9 * point.norm())
        << problem.targets[k].id;
  }
}

TEST_F(BundleTest, AdjustedPointsTheSchurPathAgreesWithADenseReferenceProblem) {
  ExpectTheSchurPathToAgreeWithADenseReference(/*b_is_tie=*/false);
}

TEST_F(BundleTest, ATieTargetTheSchurPathAgreesWithADenseReferenceProblem) {
  ExpectTheSchurPathToAgreeWithADenseReference(/*b_is_tie=*/true);
}

TEST_F(BundleTest, OutlierRoundsOnTheBuiltProblemEqualAFreshSolveOfTheKeptSightings) {
  CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_, 20), truth_, noise_, 5);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0, 1), shortfall(200, 800);
  for (Observation& o : problem.observations) {
    if (u(rng) < 0.15) o.sighting.range_m -= shortfall(rng);
  }
  const std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(problem, noise_);
  const SensorConfig config;
  const NonlinearSummary rounds = EstimateNonlinear(problem, covariances, config, truth_ * 0.5);
  ASSERT_TRUE(rounds.usable && rounds.covariance_computed);
  ASSERT_FALSE(rounds.outliers.empty());

  CalibrationProblem kept;
  kept.targets = problem.targets;
  std::vector<Eigen::Matrix3d> kept_covariances;
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    if (!rounds.used[i]) continue;
    kept.observations.push_back(problem.observations[i]);
    kept_covariances.push_back(covariances[i]);
  }
  ASSERT_LT(kept.observations.size(), problem.observations.size());
  NonlinearOptions once;
  once.outlier_rejection_rounds = 0;
  const NonlinearSummary fresh = EstimateNonlinear(kept, kept_covariances, config, truth_ * 0.5, once);
  ASSERT_TRUE(fresh.usable && fresh.covariance_computed);
  // Both stop at Ceres' parameter tolerance (1e-8 relative): far inside a
  // thousandth of a sigma.
  for (int k = 0; k < 5; ++k) {
    const double sigma = std::sqrt(fresh.covariance(k, k));
    EXPECT_NEAR(rounds.values[k], fresh.values[k], 1e-3 * sigma) << geo::kTerms[k].key;
    EXPECT_NEAR(std::sqrt(rounds.covariance(k, k)), sigma, 1e-6 * sigma) << geo::kTerms[k].key;
  }
}

TEST_F(BundleTest, InformationAndResidualsDoNotDependOnTheNumberOfThreads) {
  // Several chunks (calib/src/parallel.h), summed in a fixed order: equal to the last bit.
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_, 2000), truth_, noise_, 7);  // 12000
  const std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(problem, noise_);
  BundleOptions one, two;
  two.num_threads = 2;
  const Bundle a(problem, covariances, SensorConfig{}, one), b(problem, covariances, SensorConfig{}, two);
  const std::vector<bool> all(problem.observations.size(), true);
  const Eigen::MatrixXd ia = a.Information(all, true, true), ib = b.Information(all, true, true);
  EXPECT_EQ(ia, ib);
  std::vector<double> wa, wb;
  std::vector<Eigen::Vector3d> ea, eb;
  a.Evaluate(wa, ea);
  b.Evaluate(wb, eb);
  EXPECT_EQ(wa, wb);
  EXPECT_EQ(ea, eb);
}

TEST_F(BundleTest, ACovarianceThatCannotBeWhitenedIsAFailureNamingTheLine) {
  CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_, 4), truth_, noise_, 9);
  std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(problem, noise_);
  covariances[2] = Eigen::Matrix3d::Zero();
  const Bundle bundle(problem, covariances, SensorConfig{});
  EXPECT_NE(bundle.failure().find("line " + std::to_string(problem.observations[2].line)),
            std::string::npos)
      << bundle.failure();
}

}  // namespace
}  // namespace eocal::calib
