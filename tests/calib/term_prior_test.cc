// A Gaussian prior on some of the terms (--prior: a lab calibration, an
// earlier flight): it adds its information to the flight's, pins what it
// is sure of, and the posterior std it reports is the spread it has.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {
namespace {

using geo::Term;

class TermPriorTest : public ::testing::Test {
 protected:
  TermPriorTest() {
    geo::At(truth_, Term::kRangeBias) = 1.5;
    options_.noise = testing::ModernNoise();
    options_.check_model = false;
    options_.nonlinear.loss = Loss::kNone;  // the information adds exactly without a loss
    options_.sensor.free = ParameterLayout(std::vector<Term>(
        {Term::kPosYaw, Term::kPosPitch, Term::kPosRoll, Term::kGimbalAzimuth, Term::kGimbalPitch, Term::kRangeBias}));
  }
  CalibrationProblem Flight(std::uint64_t seed) const {
    return testing::MakeProblem(cp_, testing::WellPosedPoses(frame_, 12), truth_, testing::ModernNoise(), seed);
  }
  // A prior on range_bias_m and pos_pitch, correlated.
  TermPrior PriorAround(double range_bias_m, double pos_pitch_rad, double scale) const {
    TermPrior p;
    p.terms = {Term::kRangeBias, Term::kPosPitch};
    p.mean = Eigen::Vector2d(range_bias_m, pos_pitch_rad);
    const Eigen::Vector2d std(0.08 * scale, 2e-5 * scale);
    Eigen::Matrix2d correlation;
    correlation << 1, 0.4, 0.4, 1;
    p.covariance = std.asDiagonal() * correlation * std.asDiagonal();
    p.source = "test";
    return p;
  }
  Target cp_ = testing::PaperSimulationPoint();
  geo::EnuFrame frame_{cp_.position};
  geo::SensorVector truth_ = testing::PaperTable1Errors();
  CalibrateOptions options_;
};

TEST_F(TermPriorTest, PosteriorInformationIsPriorPlusFlightInformation) {
  const CalibrationProblem problem = Flight(3);
  const CalibrationResult flight = Calibrate(problem, options_);
  CalibrateOptions with = options_;
  with.sensor.prior = PriorAround(1.5, geo::At(truth_, Term::kPosPitch), 1.0);
  const CalibrationResult posterior = Calibrate(problem, with);
  ASSERT_TRUE(flight.nonlinear && posterior.nonlinear);
  // The prior's information embedded in the free terms, less the default
  // prior it replaces on its two terms (1e-5 of theirs; kept for exactness).
  const ParameterLayout& layout = options_.sensor.free;
  Eigen::MatrixXd prior_information = Eigen::MatrixXd::Zero(6, 6);
  const Eigen::Matrix2d inverse = with.sensor.prior.covariance.inverse();
  const int at[2] = {layout.IndexOf(Term::kRangeBias), layout.IndexOf(Term::kPosPitch)};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) prior_information(at[a], at[b]) = inverse(a, b);
    const double sigma = options_.nonlinear.default_prior_sizes * layout.TypicalSizes()[at[a]];
    prior_information(at[a], at[a]) -= 1 / (sigma * sigma);
  }
  const Eigen::MatrixXd expected = flight.nonlinear->covariance.inverse() + prior_information;
  const Eigen::MatrixXd got = posterior.nonlinear->covariance.inverse();
  // Both at nearly the same point (the prior moves the estimate by a
  // fraction of a sigma): equal to 1 % in every entry's scale.
  const Eigen::VectorXd d = expected.diagonal().cwiseSqrt().cwiseInverse();
  EXPECT_LT((d.asDiagonal() * (got - expected) * d.asDiagonal()).cwiseAbs().maxCoeff(), 0.01);
  // And the posterior is tighter than either on the prior's terms.
  for (const int i : at) {
    EXPECT_LT(posterior.nonlinear->covariance(i, i), flight.nonlinear->covariance(i, i));
  }
  // The share of range_bias_m's information from the prior is reported.
  const Eigen::VectorXd& share = posterior.nonlinear_summary->prior_share;
  ASSERT_EQ(share.size(), 6);
  const double expected_share =
      1 - posterior.nonlinear->covariance(at[0], at[0]) / flight.nonlinear->covariance(at[0], at[0]);
  EXPECT_NEAR(share[at[0]], expected_share, 0.01);
  EXPECT_LT(flight.nonlinear_summary->prior_share[at[0]], 1e-3) << "the default prior adds ~nothing";
}

TEST_F(TermPriorTest, AVeryTightPriorPinsTheEstimateAndSaysSo) {
  CalibrateOptions with = options_;
  // 8 um and 2 nrad, a few of the flight's sigmas from the truth: the
  // estimate stays where the prior says.
  const double pitch = geo::At(truth_, Term::kPosPitch) + 5e-5;
  with.sensor.prior = PriorAround(1.6, pitch, 1e-4);
  const CalibrationResult r = Calibrate(Flight(4), with);
  ASSERT_TRUE(r.nonlinear);
  EXPECT_NEAR(geo::At(r.nonlinear->values, Term::kRangeBias), 1.6, 5 * 0.08e-4);
  EXPECT_NEAR(geo::At(r.nonlinear->values, Term::kPosPitch), pitch, 5 * 2e-9);
  const int i = options_.sensor.free.IndexOf(Term::kRangeBias);
  EXPECT_GT(r.nonlinear_summary->prior_share[i], 0.99);
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.find("the std of range_bias_m is set by its prior (test)") == 0;
  EXPECT_TRUE(warned) << ::testing::PrintToString(r.warnings);
}

TEST_F(TermPriorTest, APriorOnATermNotEstimatedIsIgnoredWithAWarning) {
  CalibrateOptions with = options_;
  with.sensor.prior = PriorAround(1.5, geo::At(truth_, Term::kPosPitch), 1.0);
  with.sensor.prior.terms[0] = Term::kTimeOffset;  // not estimated here
  const CalibrationResult r = Calibrate(Flight(5), with);
  bool warned = false;
  for (const std::string& w : r.warnings) {
    warned |= w == "the prior on time_offset_s (test) is ignored: time_offset_s is not estimated in this run";
  }
  EXPECT_TRUE(warned) << ::testing::PrintToString(r.warnings);
}

TEST_F(TermPriorTest, ThePosteriorStdIsTheSpreadWhenThePriorIsRight) {
  // 100 flights; each prior's mean is a draw around the truth from the
  // prior's own covariance (a lab calibration as good as it says), so the
  // posterior's error is N(0, C_post). Sample std relative error 7 %: 30 %
  // is four of them. The prior carries about half of range_bias_m here.
  constexpr int kTrials = 100;
  const int i = options_.sensor.free.IndexOf(Term::kRangeBias);
  const int j = options_.sensor.free.IndexOf(Term::kPosPitch);
  std::mt19937_64 rng(77);
  std::normal_distribution<double> n01;
  double sum = 0, sum2 = 0, reported = 0, sum_j = 0, sum2_j = 0, reported_j = 0, share = 0;
  for (int t = 0; t < kTrials; ++t) {
    const TermPrior shape = PriorAround(0, 0, 1.0);
    const Eigen::Matrix2d l = shape.covariance.llt().matrixL();
    const Eigen::Vector2d draw = l * Eigen::Vector2d(n01(rng), n01(rng));
    CalibrateOptions with = options_;
    with.sensor.prior = PriorAround(1.5 + draw[0], geo::At(truth_, Term::kPosPitch) + draw[1], 1.0);
    const CalibrationResult r = Calibrate(Flight(100 + t), with);
    const double e = geo::At(r.nonlinear->values, Term::kRangeBias) - 1.5;
    const double e_j = geo::At(r.nonlinear->values, Term::kPosPitch) - geo::At(truth_, Term::kPosPitch);
    sum += e, sum2 += e * e, reported += r.nonlinear->covariance(i, i);
    sum_j += e_j, sum2_j += e_j * e_j, reported_j += r.nonlinear->covariance(j, j);
    share += r.nonlinear_summary->prior_share[i] / kTrials;
  }
  const double spread = std::sqrt((sum2 - sum * sum / kTrials) / (kTrials - 1));
  const double spread_j = std::sqrt((sum2_j - sum_j * sum_j / kTrials) / (kTrials - 1));
  EXPECT_NEAR(spread / std::sqrt(reported / kTrials), 1.0, 0.3);
  EXPECT_NEAR(spread_j / std::sqrt(reported_j / kTrials), 1.0, 0.3);
  EXPECT_GT(share, 0.2);
  EXPECT_LT(share, 0.8);
}

}  // namespace
}  // namespace eocal::calib
