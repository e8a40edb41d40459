// Every kind of observation through the same pipeline: a sighting without
// a range and an image observation beside the ranged sighting, each a kind
// (residuals/) and nothing else. Their residuals vanish at the truth, their
// derivatives pass Ceres' gradient checker, the bundle's covariance over
// every kind of observation and of block is ceres::Covariance's, a flight
// of them recovers the truth with the spread its std claims, and what an
// angle-only flight cannot determine (the laser's terms) comes out as such.
#include <ceres/covariance.h>
#include <ceres/gradient_checker.h>
#include <ceres/normal_prior.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "calib/cost_checks.h"
#include "calib/synthetic.h"
#include "eocal/calib/blocks/bundle.h"
#include "eocal/calib/checks/chi_square.h"
#include "eocal/calib/checks/observability.h"
#include "eocal/calib/estimators/nonlinear_estimator.h"
#include "eocal/calib/residuals/observation_kinds.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

constexpr double kFocalLengthPx = 8000;  // a 1 deg field of view over 140 px
constexpr double kPixelSigma = 2.0;  // 0.014 deg at f: the image dominates its kind's noise

// Sightings of `target` (index `t` of the problem) from `poses` with the
// terms `truth`, each of the kind i % 3 picks (ranged, angle-only, image);
// an image observation looks 0.3 deg off the target, where the model at the
// truth puts it in the image; then the input noise, and the pixel's.
void AddObservations(CalibrationProblem& p, int t, const std::vector<geo::Sighting>& poses,
                     const geo::SensorVector& truth, const geo::SightingNoise& noise, std::mt19937_64& rng,
                     bool only_angles = false, double pixel_sigma = kPixelSigma) {
  const Eigen::Vector3d target = geo::EcefFromGeodetic(p.targets[t].position);
  std::normal_distribution<double> gauss;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    Observation o;
    o.sighting = SightingOf(poses[k], target, truth);
    o.kind = only_angles ? ObservationKind::kAngleOnly : static_cast<ObservationKind>(k % 3);
    if (o.kind == ObservationKind::kImage) {
      o.sighting.gimbal_azimuth_rad += 0.3 * kRadPerDeg * std::sin(0.9 * k);
      o.sighting.gimbal_pitch_rad += 0.3 * kRadPerDeg * std::cos(0.9 * k);
      const geo::Sighting& s = o.sighting;
      const geo::ViewInEcef<double> view = geo::CorrectedViewInEcef(
          geo::GeometryOf(s, geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m})), geo::SensorModelFrom(truth));
      const Eigen::Vector3d in_view = view.ecef_from_view.transpose() * (target - view.origin_m);
      p.images.resize(p.observations.size() + 1);
      p.images.back() = {kFocalLengthPx * in_view.x() / in_view.z() + pixel_sigma * gauss(rng),
                         kFocalLengthPx * in_view.y() / in_view.z() + pixel_sigma * gauss(rng), kFocalLengthPx,
                         pixel_sigma};
    }
    AddNoise(noise, rng, o.sighting);
    o.target = t;
    o.line = p.observations.size() + 2;
    p.observations.push_back(o);
    p.images.resize(p.observations.size());  // beside every observation
  }
}

// The norm of the first `rows` of r (the rest are zero for a kind of fewer).
double NormOf(const Eigen::Vector3d& r, int rows) { return rows == 3 ? r.norm() : r.head<2>().norm(); }

class ObservationKindsTest : public ::testing::Test {
 protected:
  Target a_{"A", testing::PaperSimulationPoint().position, 0.5};
  geo::EnuFrame frame_{a_.position};
  geo::SensorVector truth_ = testing::PaperTable1Errors();
  geo::SightingNoise modern_ = testing::ModernNoise();

  // A surveyed point A and a tie target B 1 km from it, each sighted from a
  // well-posed flight, every third observation of each kind.
  CalibrationProblem MixedFlight(std::uint64_t seed, const geo::SightingNoise& noise,
                                 double pixel_sigma = kPixelSigma) const {
    CalibrationProblem p;
    p.has_motion = true;
    Target b{"B", geo::GeodeticFromEcef(frame_.EcefFromEnu({800, -600, 20})), 0, TargetKind::kTie};
    p.targets = {a_, b};
    std::mt19937_64 rng(seed);
    AddObservations(p, 0, testing::WellPosedPoses(frame_, 8), truth_, noise, rng, false, pixel_sigma);
    AddObservations(p, 1, testing::WellPosedPoses(geo::EnuFrame(b.position), 8), truth_, noise, rng, false,
                    pixel_sigma);
    return p;
  }
};

TEST_F(ObservationKindsTest, NoiseFreeObservationsOfEveryKindHaveNoResidualAtTheTruth) {
  geo::SightingNoise none;
  none.sigma.setZero();
  CalibrationProblem p = MixedFlight(1, none, /*pixel_sigma=*/0);
  p.targets[1].kind = TargetKind::kControlPoint;  // at its true position, fixed
  std::vector<Eigen::Matrix3d> identity(p.observations.size(), Eigen::Matrix3d::Identity());
  const auto prepared = PrepareObservations(p, identity);
  const SensorBlock at_truth(ParameterLayout::PaperAngles(), truth_);
  const Eigen::VectorXd truth = at_truth.layout.Gather(truth_);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(5);
  int kinds_seen[3] = {0, 0, 0};
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    const std::unique_ptr<ceres::CostFunction> cost(MakeObservationCost(*prepared, i, at_truth, false));
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    const double* at[] = {truth.data()};
    ASSERT_TRUE(cost->Evaluate(at, r.data(), nullptr));
    const int rows = RowsOf(p.observations[i].kind);
    // Metres (ranged, across the line of sight) or pixels (image), whitened by 1.
    EXPECT_LT(NormOf(r, rows), 1e-5) << "observation " << i << " of kind " << rows;
    const double* before[] = {zero.data()};
    ASSERT_TRUE(cost->Evaluate(before, r.data(), nullptr));
    EXPECT_GT(NormOf(r, rows), 1.0) << "observation " << i;  // the uncorrected model misses
    ++kinds_seen[static_cast<int>(p.observations[i].kind)];
  }
  for (const int n : kinds_seen) EXPECT_GT(n, 10);
}

TEST_F(ObservationKindsTest, EveryKindsDerivativesPassCeresGradientChecker) {
  const CalibrationProblem p = MixedFlight(2, modern_);
  const auto prepared = PrepareObservations(p, ObservationCovariances(p, modern_));
  ASSERT_TRUE(prepared->failure.empty()) << prepared->failure;
  geo::SensorVector held = truth_;
  for (const geo::TermInfo& t : geo::kTerms) {
    if (!t.paper_angle) geo::At(held, t.term) = (geo::IndexOf(t.term) % 3 - 1.2) * 3 * t.typical;
  }
  const SensorBlock sensor(ParameterLayout::AllTerms(), held);
  const Eigen::VectorXd at = sensor.layout.Gather(held * 0.7);
  const Eigen::Vector3d offset(0.3, -0.2, 0.1);
  for (std::size_t i = 0; i < 9; ++i) {  // three of each kind
    for (const bool adjusted : {false, true}) {
      const std::unique_ptr<ceres::CostFunction> cost(MakeObservationCost(*prepared, i, sensor, adjusted));
      std::vector<const double*> parameters = {at.data()};
      if (adjusted) parameters.push_back(offset.data());
      // The target block of a kind whose offset enters through a fixed
      // Jacobian (an image's, at the logged geometry) is exact to that
      // linearisation: a part in 10^3 of the column.
      const double target_tolerance = p.observations[i].kind == ObservationKind::kImage ? 2e-3 : 1e-7;
      testing::ExpectJacobiansMatchNumericDifferences(*cost, parameters, "observation " + std::to_string(i), 1e-7,
                                                      target_tolerance);
    }
  }
}

// The target block's offset d moves each kind's error as moving the
// target itself by d does (the exact model, prepared afresh): the constant
// Jacobian with which the offset enters (-I, -B^T, an image's A) is the
// right one, to its linearisation: exact for a ranged sighting, second
// order across the line of sight, and for an image A at the logged
// geometry, which the terms turn by their angles (0.3 deg here: 5e-3 of
// the shift's effect, 0.01 px of a 2 px sigma).
TEST_F(ObservationKindsTest, TheTargetsOffsetMovesEveryKindsErrorAsMovingTheTargetDoes) {
  geo::SightingNoise none;
  none.sigma.setZero();
  const CalibrationProblem p = MixedFlight(4, none, 0);
  const Eigen::Vector3d d(1.2, -1.5, 0.6);  // east, north, up (m)
  CalibrationProblem moved = p;
  moved.targets[0].position = geo::GeodeticFromEcef(frame_.EcefFromEnu(d));
  const std::vector<Eigen::Matrix3d> identity(p.observations.size(), Eigen::Matrix3d::Identity());
  const auto prepared = PrepareObservations(p, identity);
  const auto prepared_moved = PrepareObservations(moved, identity);
  const SensorBlock sensor(ParameterLayout::PaperAngles(), truth_);
  const Eigen::VectorXd truth = sensor.layout.Gather(truth_);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    if (p.observations[i].target != 0) continue;
    const int rows = RowsOf(p.observations[i].kind);
    const std::unique_ptr<ceres::CostFunction> offset_cost(MakeObservationCost(*prepared, i, sensor, true));
    const std::unique_ptr<ceres::CostFunction> moved_cost(MakeObservationCost(*prepared_moved, i, sensor, true));
    Eigen::Vector3d r_offset = Eigen::Vector3d::Zero(), r_moved = Eigen::Vector3d::Zero(),
                    r_still = Eigen::Vector3d::Zero();
    const double* with_offset[] = {truth.data(), d.data()};
    const double* without[] = {truth.data(), zero.data()};
    ASSERT_TRUE(offset_cost->Evaluate(with_offset, r_offset.data(), nullptr));
    ASSERT_TRUE(moved_cost->Evaluate(without, r_moved.data(), nullptr));
    ASSERT_TRUE(offset_cost->Evaluate(without, r_still.data(), nullptr));
    const double effect = NormOf(r_moved - r_still, rows);
    EXPECT_GT(effect, 0.1) << "observation " << i;  // metres or pixels: the shift shows
    const double tolerance = p.observations[i].kind == ObservationKind::kImage ? 1e-2 : 1e-3;
    EXPECT_LE(NormOf(r_offset - r_moved, rows), tolerance * effect) << "observation " << i;
  }
}

// The bundle (DENSE_SCHUR, the targets eliminated; the reduced information
// of blocks/reduced_system.h) against a problem of the test's own holding
// every block densely, whose covariance ceres::Covariance computes over
// all of them: every kind of observation, a surveyed point and a tie target.
TEST_F(ObservationKindsTest, TheSchurPathAgreesWithCeresCovarianceOverEveryKindOfObservationAndBlock) {
  const CalibrationProblem problem = MixedFlight(3, modern_);
  const std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(problem, modern_);
  const SensorConfig config;  // the five angles
  NonlinearOptions options;
  options.outlier_rejection_rounds = 0;
  const NonlinearSummary summary = EstimateNonlinear(problem, covariances, config, truth_, options);
  ASSERT_TRUE(summary.usable && summary.covariance_computed);
  ASSERT_EQ(summary.adjusted_targets.size(), 2u);

  const SensorBlock sensor(config.free, config.values);
  const std::shared_ptr<const PreparedObservations> prepared = PrepareObservations(problem, covariances);
  Eigen::VectorXd at = config.free.Gather(summary.values);
  std::vector<Eigen::Vector3d> offsets = {summary.adjusted_targets[0].shift_enu_m,
                                          summary.adjusted_targets[1].shift_enu_m};
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem dense(problem_options);
  ceres::HuberLoss huber(options.loss_scale);
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    dense.AddResidualBlock(MakeObservationCost(*prepared, i, sensor, true), &huber, at.data(),
                           offsets[problem.observations[i].target].data());
  }
  dense.AddResidualBlock(new ceres::NormalPrior(Eigen::Matrix3d::Identity() / a_.sigma_m, ceres::Vector::Zero(3)),
                         nullptr, offsets[0].data());
  const Eigen::VectorXd prior_sigma = options.default_prior_sizes * config.free.TypicalSizes();
  dense.AddResidualBlock(new ceres::NormalPrior(prior_sigma.cwiseInverse().asDiagonal(), ceres::Vector::Zero(5)),
                         nullptr, at.data());
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {at.data(), at.data()}, {offsets[0].data(), offsets[0].data()}, {offsets[1].data(), offsets[1].data()}};
  ASSERT_TRUE(covariance.Compute(blocks, &dense));
  Eigen::Matrix<double, 5, 5, Eigen::RowMajor> expected;
  ASSERT_TRUE(covariance.GetCovarianceBlock(at.data(), at.data(), expected.data()));
  // Two factorisations of the same matrix: equal to rounding times the
  // condition number.
  EXPECT_LE((summary.covariance - Eigen::MatrixXd(expected)).norm(), 1e-8 * expected.norm());
  for (int k = 0; k < 2; ++k) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> point;
    ASSERT_TRUE(covariance.GetCovarianceBlock(offsets[k].data(), offsets[k].data(), point.data()));
    EXPECT_LE((summary.adjusted_targets[k].covariance_enu_m2 - Eigen::Matrix3d(point)).norm(), 1e-8 * point.norm())
        << problem.targets[k].id;
  }
}

// 400 flights of mixed kinds at today's noise, each with fresh noise: the
// estimate's Mahalanobis distance from the truth under its own covariance
// is chi-square with 5 degrees of freedom when the std is honest. Its mean
// over N flights has a standard error of sqrt(2 * 5 / N) = 0.16; the band
// is 3.5 of them. 95 % ellipsoids: coverage within 3.5 binomial errors.
TEST_F(ObservationKindsTest, AFlightOfEveryKindRecoversTheTruthWithTheSpreadItsStdClaims) {
  constexpr int kFlights = 400;
  double mean_m2 = 0, covered = 0;
  const double chi2_95 = ChiSquareQuantileAbove(0.05, 5);
  for (int f = 0; f < kFlights; ++f) {
    const CalibrationProblem problem = MixedFlight(100 + f, modern_);
    const NonlinearSummary s =
        EstimateNonlinear(problem, ObservationCovariances(problem, modern_), SensorConfig{}, truth_ * 0.5);
    ASSERT_TRUE(s.usable && s.covariance_computed) << f;
    const Eigen::VectorXd e = testing::Angles(s.values) - testing::Angles(truth_);
    const double m2 = e.dot(s.covariance.ldlt().solve(e));
    mean_m2 += m2 / kFlights;
    covered += m2 < chi2_95 ? 1.0 / kFlights : 0;
  }
  std::printf("mean m2 %.3f coverage %.3f\n", mean_m2, covered);
  EXPECT_NEAR(mean_m2, 5, 3.5 * std::sqrt(2 * 5.0 / kFlights));
  EXPECT_NEAR(covered, 0.95, 3.5 * std::sqrt(0.95 * 0.05 / kFlights));
}

TEST_F(ObservationKindsTest, AnAngleOnlyFlightDeterminesNoneOfTheLasersTerms) {
  CalibrationProblem p;
  p.has_motion = true;
  p.targets = {a_};
  std::mt19937_64 rng(7);
  AddObservations(p, 0, testing::WellPosedPoses(frame_, 10), truth_, modern_, rng, /*only_angles=*/true);
  const ParameterLayout layout({geo::Term::kPosYaw, geo::Term::kPosPitch, geo::Term::kPosRoll,
                                geo::Term::kGimbalAzimuth, geo::Term::kGimbalPitch, geo::Term::kRangeBias,
                                geo::Term::kRangeScale});
  const NonlinearSummary s = EstimateNonlinear(p, ObservationCovariances(p, modern_), SensorConfig{layout, {}, {}},
                                               truth_);
  ASSERT_TRUE(s.usable);
  // No information at all on the laser's terms: their rows are zero.
  for (const geo::Term t : {geo::Term::kRangeBias, geo::Term::kRangeScale}) {
    EXPECT_EQ(s.information.row(layout.IndexOf(t)).norm(), 0.0) << geo::KeyOf(t);
  }
  const Observability o = AnalyseObservability(s.information, layout, s.values);
  bool named_bias = false;
  for (const WeakDirection& w : o.weak_directions) {
    named_bias |= std::find(w.involved.begin(), w.involved.end(), geo::Term::kRangeBias) != w.involved.end();
  }
  EXPECT_TRUE(named_bias);
}

}  // namespace
}  // namespace eocal::calib
