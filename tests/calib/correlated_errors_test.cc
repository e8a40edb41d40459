// The model of errors correlated in time: the simulated Gauss-Markov draws,
// the decorrelated residuals (innovations) and the chain's elimination,
// each against the dense covariance it stands for.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <vector>

#include "calib/synthetic.h"
#include "eocal/calib/blocks/pos_error_chain.h"
#include "eocal/calib/checks/correlation_in_time.h"
#include "eocal/calib/residuals/prepared_observations.h"
#include "eocal/calib/residuals/correlated_errors.h"
#include "eocal/calib/simulate/simulation.h"

namespace eocal::calib {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

TEST(DrawCorrelatedErrors, TheLagCorrelationIsExpOfMinusTheLagOverTauAndEqualTimesShareTheirError) {
  // 4000 sightings 2 s apart (every time twice), tau 30 s on yaw only.
  geo::SightingNoise noise;
  const int yaw = geo::IndexOf(geo::Quantity::kYaw);
  noise.correlation_time_s[yaw] = 30;
  std::vector<double> times;
  for (int k = 0; k < 4000; ++k) times.insert(times.end(), {2.0 * k, 2.0 * k});
  std::mt19937_64 rng(7);
  const std::vector<geo::NoiseVector> e = DrawCorrelatedErrors(times, noise, rng);
  const double sigma = noise.sigma[yaw];
  double variance = 0;
  for (int k = 0; k < 4000; ++k) {
    EXPECT_EQ(e[2 * k][yaw], e[2 * k + 1][yaw]);
    EXPECT_EQ(e[2 * k][0], 0.0);  // latitude is white: not drawn here
    variance += e[2 * k][yaw] * e[2 * k][yaw] / 4000;
  }
  // 4000 draws with an effective ~4000 / (1 + 2 * 15) ~ 130 independent: the
  // variance's relative standard error ~ sqrt(2 / 130) = 0.12.
  EXPECT_NEAR(variance / (sigma * sigma), 1.0, 0.4);
  for (const int lag : {1, 5, 15}) {
    double sum = 0;
    for (int k = 0; k + lag < 4000; ++k) sum += e[2 * k][yaw] * e[2 * (k + lag)][yaw];
    const double rho = sum / (4000 - lag) / variance;
    // The sample autocorrelation's standard error, ~ sqrt((1 + 2 sum rho^2) / N) <~ 0.1 here.
    EXPECT_NEAR(rho, std::exp(-2.0 * lag / 30), 0.25) << "lag " << lag;
  }
}

// A chain by hand: irregular times (two observations at one of them),
// two correlated quantities, random effects.
CorrelatedErrors HandMadeChain(const std::vector<double>& times, std::mt19937_64& rng) {
  CorrelatedErrors c;
  c.quantities = {3, 5};
  c.tau_s = {20, 200};
  std::vector<std::size_t> order(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return times[a] < times[b]; });
  c.knot_of.assign(times.size(), -1);
  c.by_knot = order;
  for (std::size_t s = 0; s < order.size(); ++s) {
    const double t = times[order[s]];
    if (c.knot_time_s.empty() || t - c.knot_time_s.back() > kSameKnotS) {
      c.knot_time_s.push_back(t);
      c.knot_start.push_back(s);
    }
    c.knot_of[order[s]] = static_cast<int>(c.knot_time_s.size()) - 1;
  }
  c.knot_start.push_back(order.size());
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t i = 0; i < 3 * 2 * times.size(); ++i) c.effect.push_back(2 * gauss(rng));
  return c;
}

// The residuals' whole covariance: I + M C M^T, C_q(i, j) = exp(-|t_i - t_j| / tau_q).
Eigen::MatrixXd DenseCovariance(const CorrelatedErrors& c, const std::vector<double>& times) {
  const int n = static_cast<int>(times.size());
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Identity(3 * n, 3 * n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Map<const RowMajor> mi(c.EffectOf(i), 3, 2);
    for (int j = 0; j < n; ++j) {
      const Eigen::Map<const RowMajor> mj(c.EffectOf(j), 3, 2);
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (int q = 0; q < 2; ++q) cov(q, q) = std::exp(-std::abs(times[i] - times[j]) / c.tau_s[q]);
      sigma.block(3 * i, 3 * j, 3, 3) += mi * cov * mj.transpose();
    }
  }
  return sigma;
}

const std::vector<double> kTimes = {0, 3, 1, 1, 40, 41.5, 300, 7};

std::vector<double> UnitNormals(std::size_t n, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> r(n);
  for (double& x : r) x = gauss(rng);
  return r;
}

TEST(Innovations, TheirSquaresSumToTheResidualsWholeGeneralisedChiSquare) {
  std::mt19937_64 rng(3);
  const CorrelatedErrors c = HandMadeChain(kTimes, rng);
  const std::vector<double> r = UnitNormals(3 * kTimes.size(), rng);
  const std::vector<int> rows(kTimes.size(), 3);
  const std::vector<double> chi = Innovations(c, rows, r, std::vector<char>(kTimes.size(), 0));
  const Eigen::Map<const Eigen::VectorXd> rv(r.data(), r.size());
  const double dense = rv.dot(DenseCovariance(c, kTimes).ldlt().solve(rv));
  double sum = 0;
  for (const double x : chi) sum += x;
  EXPECT_NEAR(sum, dense, 1e-9 * dense);
  // Without the chain's correlation the sum would be another number.
  EXPECT_GT(std::abs(rv.squaredNorm() - dense), 0.1 * dense);
}

TEST(Innovations, AnExcludedObservationInformsNothingAfterIt) {
  std::mt19937_64 rng(4);
  const CorrelatedErrors c = HandMadeChain(kTimes, rng);
  const std::vector<double> r = UnitNormals(3 * kTimes.size(), rng);
  std::vector<char> excluded(kTimes.size(), 0);
  excluded[1] = 1;  // t = 3
  const std::vector<int> rows(kTimes.size(), 3);
  const std::vector<double> with = Innovations(c, rows, r, excluded);
  std::vector<double> moved = r;
  for (int k = 0; k < 3; ++k) moved[3 + k] += 100;  // any value: it is not used
  const std::vector<double> again = Innovations(c, rows, moved, excluded);
  for (std::size_t i = 0; i < kTimes.size(); ++i) {
    if (i != 1) {
      EXPECT_DOUBLE_EQ(with[i], again[i]) << i;
    }
  }
  EXPECT_GT(again[1], with[1]);
}

TEST(ReduceWithChain, IsTheGeneralisedLeastSquaresInformationAndGradientOverTheTerms) {
  std::mt19937_64 rng(5);
  const CorrelatedErrors c = HandMadeChain(kTimes, rng);
  const int k = 4, n = static_cast<int>(kTimes.size());
  std::normal_distribution<double> gauss(0.0, 1.0);
  RowMajor j(3 * n, k), jp(3 * n, 3);
  Eigen::VectorXd r(3 * n);
  for (int i = 0; i < 3 * n; ++i) {
    r[i] = gauss(rng);
    for (int x = 0; x < k; ++x) j(i, x) = gauss(rng);
    for (int x = 0; x < 3; ++x) jp(i, x) = -(i % 3 == x ? 1.0 : 0.0);  // a ranged sighting's -I
  }
  // Observations 0, 2 and 5 see a target surveyed to 0.5 (whitened units).
  const double sigma = 0.5;
  const std::vector<int> of_target = {0, 2, 5};
  std::vector<ChainedRows> rows;
  for (int i = 0; i < n; ++i) {
    const bool seen = std::find(of_target.begin(), of_target.end(), i) != of_target.end();
    rows.push_back({{3, r.data() + 3 * i, j.data() + 3 * k * i, seen ? jp.data() + 9 * i : nullptr, seen ? 0 : -1},
                    1.0, static_cast<std::size_t>(i)});
  }
  for (const ChainElimination how : {ChainElimination::kBanded, ChainElimination::kSparse}) {
  SCOPED_TRACE(how == ChainElimination::kBanded ? "banded" : "sparse");
  const ReducedSystem reduced = ReduceWithChain(k, rows, c, {BlockPrior{sigma}}, {0, 0, 0}, true, true, how);
  // Dense: the target's survey is common to its observations, sigma^2 J_p J_p^T.
  Eigen::MatrixXd cov = DenseCovariance(c, kTimes);
  for (const int a : of_target) {
    for (const int b : of_target) cov.block(3 * a, 3 * b, 3, 3) += sigma * sigma * jp.middleRows(3 * a, 3) *
                                                                     jp.middleRows(3 * b, 3).transpose();
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(cov);
  const Eigen::MatrixXd information = j.transpose() * ldlt.solve(Eigen::MatrixXd(j));
  const Eigen::VectorXd gradient = j.transpose() * ldlt.solve(r);
  EXPECT_LT((reduced.information - information).norm(), 1e-9 * information.norm());
  EXPECT_LT((reduced.gradient - gradient).norm(), 1e-9 * gradient.norm());
  // The target's covariance: the joint inverse's block, against the dense
  // information over (terms, target) with the chain marginalised.
  RowMajor joint(3 * n, k + 3);
  joint << j, RowMajor::Zero(3 * n, 3);
  for (const int a : of_target) joint.block(3 * a, k, 3, 3) = jp.middleRows(3 * a, 3);
  Eigen::MatrixXd joint_information = joint.transpose() * DenseCovariance(c, kTimes).ldlt().solve(Eigen::MatrixXd(joint));
  joint_information.bottomRightCorner<3, 3>() += Eigen::Matrix3d::Identity() / (sigma * sigma);
  const Eigen::MatrixXd joint_covariance = joint_information.inverse();
  const Eigen::Matrix3d target = TargetCovariance(reduced.targets[0], joint_covariance.topLeftCorner(k, k));
  const Eigen::Matrix3d dense_target = joint_covariance.bottomRightCorner(3, 3);
  EXPECT_LT((target - dense_target).norm(), 1e-8 * dense_target.norm());
  }
}

TEST(GaussMarkovStepCost, ItsInformationOverTheChainIsTheInverseOfTheProcessCovariance) {
  std::mt19937_64 rng(6);
  const CorrelatedErrors c = HandMadeChain(kTimes, rng);
  const int knots = static_cast<int>(c.num_knots()), q = 1, size = c.size();
  // The chain's priors as whitened rows over quantity q's states.
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(knots, knots);
  rows(0, 0) = 1;
  for (int k = 1; k < knots; ++k) {
    const GaussMarkovStepCost cost(c, k);
    std::vector<double> before(size, 0), now(size, 0), residual(size), jb(size * size), jn(size * size);
    const double* parameters[] = {before.data(), now.data()};
    double* jacobians[] = {jb.data(), jn.data()};
    cost.Evaluate(parameters, residual.data(), jacobians);
    rows(k, k - 1) = jb[q * size + q];
    rows(k, k) = jn[q * size + q];
  }
  Eigen::MatrixXd process(knots, knots);
  for (int a = 0; a < knots; ++a) {
    for (int b = 0; b < knots; ++b) process(a, b) = std::exp(-std::abs(c.knot_time_s[a] - c.knot_time_s[b]) / c.tau_s[q]);
  }
  const Eigen::MatrixXd product = rows.transpose() * rows * process;
  EXPECT_LT((product - Eigen::MatrixXd::Identity(knots, knots)).norm(), 1e-9);
}

TEST(PrepareObservations, TheKnotsAreTheDistinctTimesInOrderEachWithItsObservations) {
  CalibrationProblem problem;
  const geo::Geodetic point{45 * geo::kRadPerDeg, 125 * geo::kRadPerDeg, 150};
  problem.targets.push_back({"A", point, 0.0});
  const geo::EnuFrame frame(point);
  const std::vector<double> times = {5, 1, 1, 3, 5 + 1e-9};
  for (std::size_t i = 0; i < times.size(); ++i) {
    const geo::Sighting pose = testing::PoseAt(frame, 3000.0 + 100 * i, 2000, 3000, 0, 1, 90);
    Observation& o = problem.observations.emplace_back();
    o.sighting = SightingOf(pose, frame.origin_in_ecef_m(), geo::SensorVector::Zero());
    o.target = 0;
    o.time_s = times[i];
  }
  geo::SightingNoise noise;
  noise.correlation_time_s[geo::IndexOf(geo::Quantity::kYaw)] = 100;
  const auto prepared = PrepareObservations(problem, noise, geo::SensorVector::Zero());
  const CorrelatedErrors& c = prepared->correlated;
  ASSERT_EQ(c.size(), 1);
  EXPECT_EQ(c.knot_time_s, (std::vector<double>{1, 3, 5}));
  EXPECT_EQ(c.knot_of, (std::vector<int>{2, 0, 0, 1, 2}));
  EXPECT_EQ(c.knot_start, (std::vector<std::size_t>{0, 2, 3, 5}));
  for (std::size_t k = 0; k < c.num_knots(); ++k) {
    for (std::size_t s = c.knot_start[k]; s < c.knot_start[k + 1]; ++s) EXPECT_EQ(c.knot_of[c.by_knot[s]], int(k));
  }
  // The whitening is the white part's: yaw's sigma is in the chain instead.
  const auto white = PrepareObservations(problem, noise.WhitePart(), geo::SensorVector::Zero());
  EXPECT_EQ(prepared->sqrt_information[0], white->sqrt_information[0]);
  EXPECT_TRUE(white->correlated.empty());
}

}  // namespace
}  // namespace eocal::calib

namespace eocal::calib {
namespace {

TEST(LikelyOptimism, IsTheAr1FactorForLongPassesAndOneWithoutCorrelation) {
  EXPECT_EQ(LikelyOptimism(0, 0, 100), 1.0);
  EXPECT_EQ(LikelyOptimism(-0.1, 0.01, 100), 1.0);
  // An AR(1) series (f = 1): a long pass's mean has (1 + rho) / (1 - rho)
  // times the variance independence says.
  for (const double rho : {0.3, 0.8}) {
    EXPECT_NEAR(LikelyOptimism(rho, rho * rho, 1e5), std::sqrt((1 + rho) / (1 - rho)), 1e-3) << rho;
  }
  // Half of the variance shared by a whole pass of 100 (a -> 1): a mean's
  // variance is 0.5 / n + 0.5 of one residual's, 1 + 0.5 (n - 1) = 50.5
  // times independence.
  EXPECT_NEAR(LikelyOptimism(0.5, 0.5, 100), std::sqrt(50.5), 0.05);
}

}  // namespace
}  // namespace eocal::calib
