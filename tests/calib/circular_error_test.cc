// CE90 for elliptical horizontal errors, against its two closed-form
// limits, the circle's and the line's probabilities, a Monte Carlo of 10^6
// draws, and the fast evaluator against the exact solve.
#include "eocal/calib/targets/circular_error.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <random>

namespace eocal::calib {
namespace {

TEST(CircularError, TheCircularLimitIs2Point146SigmaAndTheLineLimit1Point645) {
  for (const double s : {0.01, 1.0, 250.0}) {
    EXPECT_NEAR(CircularErrorRadius(s, s), s * std::sqrt(-2 * std::log(0.1)), 1e-10 * s);  // 2.14596602 sigma
    EXPECT_NEAR(CircularErrorRadius(s, 0), kLe90PerSigma * s, 1e-10 * s);
    EXPECT_NEAR(Ce90(s, s), 2.1459660262893472 * s, 1e-9 * s);
    EXPECT_NEAR(Ce90(0, s), kLe90PerSigma * s, 1e-9 * s);  // either order
  }
}

TEST(CircularError, TheQuadratureIsTheClosedFormWhereThereIsOne) {
  // A circle: 1 - exp(-r^2 / 2 s^2); a line: erf(r / (sqrt(2) s)).
  for (const double r : {0.1, 0.7, 1.5, 2.5, 4.0, 7.0}) {
    EXPECT_NEAR(ProbabilityWithinRadius(2, 2, 2 * r), 1 - std::exp(-r * r / 2), 1e-13) << r;
    EXPECT_NEAR(ProbabilityWithinRadius(2, 0, 2 * r), std::erf(r / std::sqrt(2.0)), 1e-13) << r;
    EXPECT_NEAR(ProbabilityWithinRadius(2, 1e-9, 2 * r), std::erf(r / std::sqrt(2.0)), 1e-9) << r;
  }
}

TEST(CircularError, AMillionDrawsOfAnElongatedEllipseFallWithinItsCe90NinetyPercentOfTheTime) {
  // sigmas 3 and 1 m, rotated 30 deg. The binomial standard error of the
  // fraction is sqrt(0.9 x 0.1 / 10^6) = 3e-4: the band is 4 of them. The
  // circular formula's radius (2.146 x the RMS sigma, 4.80 m) and the
  // line's (1.645 x 3 = 4.93 m) hold 0.881 and 0.892: far outside it.
  const double theta = std::numbers::pi / 6;
  Eigen::Matrix2d r;
  r << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  const Eigen::Matrix2d covariance = r * Eigen::Vector2d(9, 1).asDiagonal() * r.transpose();
  const double ce90 = Ce90(covariance);
  const Eigen::Matrix2d l = covariance.llt().matrixL();
  std::mt19937_64 rng(90);
  std::normal_distribution<double> n01;
  constexpr int kDraws = 1000000;
  const double circular = 2.1460 * std::sqrt(covariance.trace() / 2), line = kLe90PerSigma * 3;
  int inside = 0, inside_circular = 0, inside_line = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double e = (l * Eigen::Vector2d(n01(rng), n01(rng))).norm();
    inside += e <= ce90, inside_circular += e <= circular, inside_line += e <= line;
  }
  const double band = 4 * std::sqrt(0.09 / kDraws);
  EXPECT_NEAR(static_cast<double>(inside) / kDraws, 0.9, band);
  EXPECT_GT(std::abs(static_cast<double>(inside_circular) / kDraws - 0.9), 5 * band);
  EXPECT_GT(std::abs(static_cast<double>(inside_line) / kDraws - 0.9), 5 * band);
}

TEST(CircularError, TheFastEvaluatorIsTheExactSolveToOnePartInABillion) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const double major = 0.01 + 100 * u(rng), minor = major * u(rng);
    const double exact = CircularErrorRadius(major, minor, 0.9);
    EXPECT_NEAR(Ce90(major, minor), exact, 1e-9 * exact) << major << " " << minor;
    EXPECT_NEAR(ProbabilityWithinRadius(major, minor, exact), 0.9, 1e-12);
  }
}

TEST(CircularError, PrincipalSigmasAreTheEllipsesAxes) {
  Eigen::Matrix2d c;
  c << 5, 2, 2, 2;  // eigenvalues 6 and 1
  const Eigen::Vector2d s = PrincipalSigmas(c);
  EXPECT_NEAR(s[0], std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(s[1], 1.0, 1e-12);
}

}  // namespace
}  // namespace eocal::calib
