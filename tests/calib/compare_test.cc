// Calibration drift: pairs of calibrations of one platform from independent
// flights differ only by their noise (the chi-square is significant at 1 %
// in about 1 % of pairs), and a real shift of one angle is found.
#include "eocal/calib/checks/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {
namespace {

// The five angles from one noisy flight of 60 sightings at today's noise.
CalibrationEstimate Calibrated(const geo::SensorVector& truth, std::uint64_t seed) {
  const Target point = testing::PaperSimulationPoint();
  const CalibrationProblem problem = testing::MakeProblem(point, testing::WellPosedPoses(geo::EnuFrame(point.position), 10),
                                                          truth, testing::ModernNoise(), seed);
  CalibrateOptions options;
  options.noise = testing::ModernNoise();
  options.check_model = false;
  options.method = Method::kNonlinear;
  const CalibrationResult r = Calibrate(problem, options);
  return {r.nonlinear->values, r.nonlinear->layout, r.nonlinear->covariance};
}

TEST(CompareCalibrations, PairsFromOneTruthAreSignificantInAtMostTwoPercentOf500) {
  // Honest covariances: 1 % expected; the binomial standard error over 500
  // pairs is 0.44 %, so 2 % is 2.2 of them above.
  const geo::SensorVector truth = testing::PaperTable1Errors();
  int significant = 0;
  double mean_chi2 = 0;
  for (int pair = 0; pair < 500; ++pair) {
    const Comparison c = CompareCalibrations(Calibrated(truth, 10000 + 2 * pair), Calibrated(truth, 10001 + 2 * pair));
    ASSERT_EQ(c.dof, 5);
    significant += c.significant;
    mean_chi2 += c.chi2 / 500;
  }
  EXPECT_LE(significant, 10);
  // And the chi-square has its mean, 5 (standard error sqrt(10 / 500) = 0.14).
  EXPECT_NEAR(mean_chi2, 5, 4 * 0.14);
}

TEST(CompareCalibrations, AFourSigmaShiftInOneAngleIsFound) {
  // pos_pitch moved by 4 standard deviations of the difference: the
  // chi-square (5 dof, non-centrality 16) passes the 1 % point in 74 % of
  // pairs (0.044 standard error over 100: the band is 3.1 of it below), and
  // the term's own z is beyond 2.58 in 92 %.
  const geo::SensorVector truth = testing::PaperTable1Errors();
  const CalibrationEstimate first = Calibrated(truth, 1), second = Calibrated(truth, 2);
  const double sigma = CompareCalibrations(first, second).terms[1].std;  // pos_pitch
  ASSERT_EQ(CompareCalibrations(first, second).terms[1].term, geo::Term::kPosPitch);
  geo::SensorVector shifted = truth;
  geo::At(shifted, geo::Term::kPosPitch) += 4 * sigma;
  int significant = 0, term_beyond = 0;
  for (int pair = 0; pair < 100; ++pair) {
    const Comparison c = CompareCalibrations(Calibrated(truth, 20000 + pair), Calibrated(shifted, 30000 + pair));
    significant += c.significant;
    term_beyond += std::abs(c.terms[1].difference / c.terms[1].std) > 2.576;
    // The shift moves a target at 5 km by about 5 km x 4 sigma.
    EXPECT_GT(c.target_shift_m, 0);
  }
  EXPECT_GE(significant, 60);
  EXPECT_GE(term_beyond, 80);
}

TEST(CompareCalibrations, TheTargetShiftOfOneAngleIsTheRangeTimesTheAngle) {
  // 0.01 deg of POS pitch moves a target 5 km away by about 5000 x 1.7e-4 =
  // 0.87 m (the most, where the line of sight is across the axis).
  CalibrationEstimate a, b;
  a.layout = b.layout = ParameterLayout::PaperAngles();
  a.covariance = b.covariance = Eigen::MatrixXd::Identity(5, 5) * 1e-8;
  geo::At(b.values, geo::Term::kPosPitch) = 0.01 * geo::kRadPerDeg;
  const Comparison c = CompareCalibrations(a, b);
  EXPECT_NEAR(c.target_shift_m, 5000 * 0.01 * geo::kRadPerDeg, 0.01);
  EXPECT_NEAR(c.terms[1].difference, 0.01 * geo::kRadPerDeg, 1e-15);
  EXPECT_NEAR(c.terms[1].std, std::sqrt(2e-8), 1e-15);
}

// pos_yaw and gimbal_azimuth are correlated -0.999 on a level flight: each
// alone is known to 0.4 deg, their sum to 0.012 deg. A drift of 0.06 deg in
// both (0.12 in the sum, 7 sigma of it) is plain in the full covariance and
// invisible in the diagonal (0.1 sigma each). Found by the mutation audit of
// issue 25: the 500 pairs test the mean chi-square, which a test without
// the correlations keeps.
TEST(CompareCalibrations, ADriftAlongTheWellDeterminedSumOfACorrelatedPairIsFound) {
  const ParameterLayout layout({geo::Term::kPosYaw, geo::Term::kGimbalAzimuth});
  const double sigma = 0.4 * geo::kRadPerDeg, rho = -0.9995;
  Eigen::Matrix2d covariance;
  covariance << sigma * sigma, rho * sigma * sigma, rho * sigma * sigma, sigma * sigma;
  CalibrationEstimate a{geo::SensorVector::Zero(), layout, covariance};
  CalibrationEstimate b = a;
  geo::At(b.values, geo::Term::kPosYaw) = 0.06 * geo::kRadPerDeg;
  geo::At(b.values, geo::Term::kGimbalAzimuth) = 0.06 * geo::kRadPerDeg;
  const Comparison c = CompareCalibrations(a, b);
  // The sum's variance 2 sigma^2 (1 + rho) per calibration, doubled for the
  // difference of two: chi-square (0.12 deg)^2 / (4 sigma^2 (1 + rho)).
  const double sum_variance = 4 * sigma * sigma * (1 + rho);
  EXPECT_NEAR(c.chi2, std::pow(0.12 * geo::kRadPerDeg, 2) / sum_variance, 1e-6 * c.chi2);
  EXPECT_TRUE(c.significant);
  // The same drift across the pair (yaw up, azimuth down) is what the flight
  // cannot see: nowhere near significant.
  geo::At(b.values, geo::Term::kGimbalAzimuth) = -0.06 * geo::kRadPerDeg;
  EXPECT_FALSE(CompareCalibrations(a, b).significant);
}

TEST(CompareCalibrations, CalibrationsThatShareNoTermCannotBeCompared) {
  CalibrationEstimate a, b;
  a.layout = ParameterLayout({geo::Term::kRangeBias});
  a.covariance = Eigen::MatrixXd::Identity(1, 1);
  b.layout = ParameterLayout({geo::Term::kTimeOffset});
  b.covariance = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_THROW(CompareCalibrations(a, b), std::invalid_argument);
}

}  // namespace
}  // namespace eocal::calib
