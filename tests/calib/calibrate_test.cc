#include "eocal/calib/pipeline/calibrate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "calib/synthetic.h"
#include "eocal/geo/input_error.h"
#include <limits>

namespace eocal::calib {
namespace {

using ::testing::HasSubstr;
using geo::kRadPerDeg;

constexpr double kSigmas = 3;  // "within 3 sigma"

void ExpectWithinSigmas(const EstimateReport& r, const geo::SensorVector& truth,
                        const char* what) {
  for (int i = 0; i < r.layout.size(); ++i) {
    const geo::Term t = r.layout.term(i);
    const double sigma = std::sqrt(r.covariance(i, i));
    EXPECT_GT(sigma, 0) << what << " " << geo::KeyOf(t);
    EXPECT_LT(std::abs(geo::At(r.values, t) - geo::At(truth, t)), kSigmas * sigma)
        << what << " " << geo::KeyOf(t) << ": estimate " << geo::At(r.values, t) << ", truth "
        << geo::At(truth, t) << ", sigma " << sigma << " (internal units)";
  }
}

class Calibrate : public ::testing::Test {
 protected:
  Target cp_ = testing::PaperSimulationPoint();
  geo::EnuFrame frame_{cp_.position};
  geo::SensorVector truth_ = testing::PaperTable1Errors();
  geo::SightingNoise noise_;
};

TEST_F(Calibrate, WellPosedFlightRecoversTheErrorsWithinThreeSigmaBothWays) {
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), truth_, noise_, 17);
  const CalibrationResult r = calib::Calibrate(problem, {});
  ASSERT_TRUE(r.linear && r.nonlinear);
  ExpectWithinSigmas(*r.linear, truth_, "linear");
  ExpectWithinSigmas(*r.nonlinear, truth_, "nonlinear");
  // Even with 30 degree banks, yaw about the vertical and azimuth about the
  // body's z axis differ only through the tilt, so that pair is the one
  // weakly separated (as the paper's section 4 found); nothing else warns.
  ASSERT_EQ(r.warnings.size(), 1u) << ::testing::PrintToString(r.warnings);
  EXPECT_THAT(r.warnings[0], HasSubstr("pos_yaw and gimbal_azimuth"));
  EXPECT_LT(r.nonlinear->fit_after.rms_m, r.fit_before.rms_m);
}

TEST_F(Calibrate, ReportedCovarianceMatchesTheSpreadOverFourHundredNoiseDraws) {
  // Two checks over 400 draws, each able to see a covariance 20 % off:
  // - each angle's reported sigma against the sample std: the ratio's
  //   relative standard error is 1/sqrt(2 * 399) = 3.5 %, and 4 of those,
  //   14 %, is the band;
  // - the whole covariance: (estimate - truth)' C^-1 (estimate - truth) has
  //   mean 5 (the dof) and std sqrt(2 * 5) per draw, so its mean over 400
  //   draws has std 0.158: 4 of those, [4.37, 5.63]. A covariance scaled
  //   by 0.6 gives 8.3, by 1.4 gives 3.6; a bias adds its own share.
  constexpr int kDraws = 400;
  constexpr double kSigmaBand = 4 / std::sqrt(2.0 * (kDraws - 1));
  const double chi2_band = 4 * std::sqrt(2.0 * 5 / kDraws);
  const std::vector<geo::Sighting> poses = testing::WellPosedPoses(frame_, 20);
  CalibrateOptions options;
  options.check_model = false;  // not what this measures, and the slow part
  const Eigen::VectorXd truth = testing::Angles(truth_);
  struct Tally {
    std::vector<Eigen::VectorXd> estimates;
    Eigen::VectorXd reported = Eigen::VectorXd::Zero(5);
    double chi2 = 0;
  } linear, nonlinear;
  auto add = [&](Tally& t, const EstimateReport& r) {
    const Eigen::VectorXd x = testing::Angles(r.values);
    t.estimates.push_back(x);
    t.reported += r.covariance.diagonal().cwiseSqrt() / kDraws;
    t.chi2 += (x - truth).dot(r.covariance.ldlt().solve(x - truth)) / kDraws;
  };
  for (int draw = 0; draw < kDraws; ++draw) {
    const CalibrationResult r = calib::Calibrate(testing::MakeProblem(cp_, poses, truth_, noise_, 1000 + draw), options);
    ASSERT_TRUE(r.linear && r.nonlinear) << "draw " << draw;
    add(linear, *r.linear);
    add(nonlinear, *r.nonlinear);
  }
  for (const auto& [name, t] : {std::pair{"linear", &linear}, std::pair{"nonlinear", &nonlinear}}) {
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(5), var = Eigen::VectorXd::Zero(5);
    for (const auto& x : t->estimates) mean += x / kDraws;
    for (const auto& x : t->estimates) var += (x - mean).cwiseAbs2() / (kDraws - 1);
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(t->reported[k] / std::sqrt(var[k]), 1.0, kSigmaBand) << name << " " << geo::KeyOf(geo::kPaperAngles[k]);
    }
    EXPECT_NEAR(t->chi2, 5.0, chi2_band) << name << ": mean whitened chi-square of estimate minus truth";
  }
}

TEST_F(Calibrate, TheLinearEstimateHoldsTheTermsNotEstimatedAtTheirValues) {
  // Noise-free sightings made with a range bias and a lever arm, both held
  // at their true values: the paper's estimate sees the model with them and
  // recovers the angles to its small-angle bias; were they left out, the
  // 5 m bias and 0.5 m arm would move the angles by ~1e-3 rad.
  geo::SensorVector truth = truth_;
  geo::At(truth, geo::Term::kRangeBias) = 5.0;
  geo::At(truth, geo::Term::kLeverArmX) = 0.5;
  geo::At(truth, geo::Term::kLeverArmZ) = -0.3;
  geo::SightingNoise no_noise;
  no_noise.sigma.setZero();
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), truth, no_noise, 1);
  CalibrateOptions options;
  options.sensor.values = WithPaperAngles(truth, Vector5d::Zero());
  const CalibrationResult r = eocal::calib::Calibrate(problem, options);
  ASSERT_TRUE(r.linear);
  for (const geo::Term t : geo::kPaperAngles) {
    // The small-angle bias: ~|d|^2 relative, 2.7e-5 rad at 0.3 deg.
    EXPECT_NEAR(geo::At(r.linear->values, t), geo::At(truth, t), 0.005 * kRadPerDeg) << geo::KeyOf(t);
  }
  EXPECT_EQ(geo::At(r.linear->values, geo::Term::kRangeBias), 5.0);
}

TEST_F(Calibrate, TheResultDoesNotDependOnTheNumberOfThreads) {
  // 3 x 4096 sightings or more, so that every pass splits into several chunks
  // and two threads really share them; half the terms free, so the solve,
  // the information and the model check of the rest all run. Equality is exact:
  // the chunks' partial sums are added in the same order on any thread count.
  // The point is surveyed to 0.5 m, so the bundle adjusts it: the Schur
  // path, whose elimination Ceres could thread in any order, too.
  Target surveyed = cp_;
  surveyed.sigma_m = 0.5;
  const CalibrationProblem problem = testing::MakeProblem(
      surveyed, testing::EveryTermPoses(frame_, /*per_line=*/800, /*per_orbit=*/400), testing::EveryTermTruth(),
      testing::ModernNoise(), 23);
  ASSERT_GT(problem.observations.size(), 3u * 4096u);
  CalibrateOptions options;
  options.noise = testing::ModernNoise();
  options.sensor.free = ParameterLayout({geo::Term::kPosYaw, geo::Term::kPosPitch, geo::Term::kPosRoll,
                                          geo::Term::kGimbalAzimuth, geo::Term::kGimbalPitch,
                                          geo::Term::kRangeBias, geo::Term::kTimeOffset});
  options.nonlinear.num_threads = 1;
  const CalibrationResult one = eocal::calib::Calibrate(problem, options);
  options.nonlinear.num_threads = 2;
  const CalibrationResult two = eocal::calib::Calibrate(problem, options);
  ASSERT_TRUE(one.nonlinear && two.nonlinear);
  ASSERT_EQ(one.nonlinear_summary->adjusted_targets.size(), 1u);
  EXPECT_EQ(one.nonlinear_summary->target_offsets, two.nonlinear_summary->target_offsets);
  EXPECT_EQ(one.nonlinear->values, two.nonlinear->values);
  EXPECT_EQ(one.nonlinear->covariance, two.nonlinear->covariance);
  ASSERT_EQ(one.nonlinear_summary->outliers.size(), two.nonlinear_summary->outliers.size());
  for (std::size_t i = 0; i < one.nonlinear_summary->outliers.size(); ++i) {
    EXPECT_EQ(one.nonlinear_summary->outliers[i].observation, two.nonlinear_summary->outliers[i].observation);
  }
  ASSERT_TRUE(one.model_check && two.model_check);
  ASSERT_EQ(one.model_check->terms.size(), two.model_check->terms.size());
  for (std::size_t i = 0; i < one.model_check->terms.size(); ++i) {
    EXPECT_EQ(one.model_check->terms[i].score, two.model_check->terms[i].score);
  }
  EXPECT_EQ(one.nonlinear->fit_after.rms_m, two.nonlinear->fit_after.rms_m);
  EXPECT_EQ(one.warnings, two.warnings);
}

TEST_F(Calibrate, ThreeDegreeErrorsBiasTheLinearEstimateAndTheCrossCheckSaysSo) {
  geo::SensorVector big = geo::SensorVector::Zero();
  for (int k = 0; k < 5; ++k) geo::At(big, geo::kPaperAngles[k]) = (k % 2 ? -3 : 3) * kRadPerDeg;
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), big, noise_, 23);
  const CalibrationResult r = calib::Calibrate(problem, {});
  ExpectWithinSigmas(*r.nonlinear, big, "nonlinear");
  double worst_linear_sigmas = 0;
  for (int k = 0; k < 5; ++k) {
    const geo::Term t = geo::kPaperAngles[k];
    const double sigma = std::sqrt(r.nonlinear->covariance(k, k));
    worst_linear_sigmas =
        std::max(worst_linear_sigmas, std::abs(geo::At(r.linear->values, t) - geo::At(big, t)) / sigma);
  }
  EXPECT_GT(worst_linear_sigmas, 10.0) << "the small-angle model should be visibly biased";
  EXPECT_THAT(r.warnings, ::testing::Contains(HasSubstr(
                              "the linear and nonlinear estimates differ by more than 3 sigma")));
}

TEST_F(Calibrate, LevelFlightOnOneHeadingNamesEveryPoorlyDeterminedPair) {
  // Level on heading north, the exact model leaves two directions free:
  // pos_yaw and gimbal_azimuth both turn the line of sight about the
  // vertical (only their sum shows), and a POS pitch error is a rotation
  // about the body's pitch axis, as is the gimbal's pitch error (only
  // pos_pitch + gimbal_pitch shows). pos_roll is determined.
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::LevelOneHeadingPoses(frame_), truth_, noise_, 31);
  const CalibrationResult r = calib::Calibrate(problem, {});
  const auto& weak = r.observability.weak_directions;
  ASSERT_EQ(weak.size(), 2u);
  auto warning_naming = [&](const std::string& a, const std::string& b) {
    return std::count_if(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) {
      return w.find(a) != std::string::npos && w.find(b) != std::string::npos;
    });
  };
  EXPECT_GE(warning_naming("pos_yaw", "gimbal_azimuth"), 1);
  EXPECT_GE(warning_naming("pos_pitch", "gimbal_pitch"), 1);
  // Each weak direction's determined combination is the sum of its pair, and
  // it is right within 3 sigma.
  int sums_checked = 0;
  for (const WeakDirection& w : weak) {
    ASSERT_EQ(w.involved.size(), 2u);
    ASSERT_EQ(w.determined.size(), 1u);
    const Combination& c = w.determined[0];
    const double a = c.coefficients[c.layout.IndexOf(w.involved[0])];
    const double b = c.coefficients[c.layout.IndexOf(w.involved[1])];
    EXPECT_NEAR(std::abs(a), 1.0, 0.05);
    EXPECT_NEAR(a, b, 0.05) << "a sum";
    EXPECT_LT(std::abs(c.value - c.coefficients.dot(c.layout.Gather(truth_))), kSigmas * c.std)
        << c.Describe();
    ++sums_checked;
  }
  EXPECT_EQ(sums_checked, 2);
  // The one parameter in no weak direction is determined on its own.
  const int roll = r.nonlinear->layout.IndexOf(geo::Term::kPosRoll);
  const double roll_sigma = std::sqrt(r.nonlinear->covariance(roll, roll));
  EXPECT_LT(std::abs(geo::At(r.nonlinear->values, geo::Term::kPosRoll) -
                     geo::At(truth_, geo::Term::kPosRoll)),
            kSigmas * roll_sigma);
}

TEST_F(Calibrate, SightingsFromOnePoseAreRefusedWithAdviceOnWhatToFly) {
  const geo::Sighting pose = testing::PoseAt(frame_, 2000, 0, 3000, 0, 0, 0);
  geo::SightingNoise no_noise;
  no_noise.sigma.setZero();
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, std::vector<geo::Sighting>(40, pose), truth_, no_noise, 1);
  try {
    calib::Calibrate(problem, {});
    FAIL() << "expected CalibrationError";
  } catch (const CalibrationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("40 sightings from 1 distinct platform poses"));
    EXPECT_THAT(e.what(), HasSubstr("45, 135, 225 and 315 degrees"));
  }
  CalibrationProblem two = problem;
  two.observations.resize(2);
  EXPECT_THROW(calib::Calibrate(two, {}), CalibrationError);
}

TEST_F(Calibrate, ANonFiniteSightingIsAFailureNeverANanEstimate) {
  // The readers refuse NaN; a library caller might not: the solve must fail
  // loudly rather than return NaN angles.
  CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), truth_, noise_, 71);
  problem.observations[5].sighting.range_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(calib::Calibrate(problem, {}), CalibrationError);
}

TEST_F(Calibrate, ASolveThatDoesNotConvergeFallsBackToTheLinearEstimateAndSaysWhy) {
  const CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), truth_, noise_, 73);
  CalibrateOptions options;
  options.nonlinear.max_iterations = 1;  // stopped before its tolerances are met
  const CalibrationResult r = calib::Calibrate(problem, options);
  ASSERT_FALSE(r.nonlinear_failure.empty());
  EXPECT_THAT(r.nonlinear_failure, HasSubstr("did not converge within 1 iterations"));
  EXPECT_FALSE(r.nonlinear.has_value());
  ASSERT_TRUE(r.linear.has_value());
  EXPECT_STREQ(r.chosen_method(), "linear");
  EXPECT_THAT(r.warnings.front(), HasSubstr("the nonlinear estimate failed"));
}

TEST_F(Calibrate, HeldOutRoutesAreNotSolvedFromAndAnUnknownRouteIsBadInput) {
  CalibrationProblem problem =
      testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), truth_, noise_, 41);
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    problem.observations[i].route = i % 5 == 0 ? "V1" : "S1";
  }
  CalibrateOptions options;
  options.holdout_routes = {"V1"};
  const CalibrationResult r = calib::Calibrate(problem, options);
  EXPECT_EQ(r.holdout_set.size(), (problem.observations.size() + 4) / 5);
  EXPECT_EQ(r.solve_set.size() + r.holdout_set.size(), problem.observations.size());
  EXPECT_EQ(r.nonlinear->holdout_after.n, r.holdout_set.size());
  EXPECT_LT(r.nonlinear->holdout_after.mean_m, r.holdout_before.mean_m);
  options.holdout_routes = {"V9"};
  EXPECT_THROW(calib::Calibrate(problem, options), InputError);
}

}  // namespace
}  // namespace eocal::calib
