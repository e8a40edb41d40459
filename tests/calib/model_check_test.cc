// The model check: a term the data call for is named, a clean flight names
// none (at the advertised rate), and the outlier rejection does not hide a
// systematic error.
#include "eocal/calib/checks/model_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {
namespace {

using ::testing::HasSubstr;
using geo::Term;

class ModelCheckTest : public ::testing::Test {
 protected:
  Target cp_ = testing::PaperSimulationPoint();
  geo::EnuFrame frame_{cp_.position};
  geo::SightingNoise noise_ = testing::ModernNoise();
  std::vector<geo::Sighting> poses_ = testing::EveryTermPoses(frame_);

  CalibrateOptions Options() const {
    CalibrateOptions o;
    o.noise = noise_;
    return o;
  }
  static bool AnyWarning(const CalibrationResult& r, const std::string& text) {
    return std::any_of(r.warnings.begin(), r.warnings.end(),
                       [&](const std::string& w) { return w.find(text) != std::string::npos; });
  }
};

TEST_F(ModelCheckTest, AFortyMillisecondLatencyCalibratedForFiveAnglesIsNamedWithItsSize) {
  geo::SensorVector truth = testing::PaperTable1Errors();
  geo::At(truth, Term::kTimeOffset) = 0.040;
  const CalibrationResult r = Calibrate(testing::MakeProblem(cp_, poses_, truth, noise_, 11), Options());
  ASSERT_TRUE(r.model_check.has_value());
  const TermCheck* dt = r.model_check->Of(Term::kTimeOffset);
  ASSERT_NE(dt, nullptr);
  EXPECT_TRUE(dt->flagged);
  EXPECT_EQ(r.model_check->Flagged().front()->term, Term::kTimeOffset) << "the most significant";
  // The one-step estimate is what adding the term would find, within its
  // 1-sigma and the five angles' bias from absorbing part of it.
  EXPECT_NEAR(dt->one_step_estimate, 0.040, 4 * dt->one_step_std + 0.004);
  EXPECT_TRUE(AnyWarning(r, "time_offset_s: score "));
  EXPECT_TRUE(AnyWarning(r, "rerun with --estimate pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,time_offset_s"));
  EXPECT_EQ(r.model_check->tested, 9);
}

TEST_F(ModelCheckTest, OnTwoHundredCleanFlightsItFalselyNamesATermAtMostTwoPercentOfTheTime) {
  // Each flight: the five angles estimated, nine terms tested at a
  // family-wise 0.001, so ~0.2 false alarms expected in 200; at most 4 (2 %)
  // allowed. The scores of the tested terms are chi-square(1): their mean over
  // the 1800 is 1 +/- sqrt(2 / 1800) = 0.033; 0.15 is 4.5 of those.
  constexpr int kFlights = 200;
  int false_alarms = 0, scores = 0;
  double score_sum = 0;
  for (int f = 0; f < kFlights; ++f) {
    const CalibrationResult r =
        Calibrate(testing::MakeProblem(cp_, poses_, testing::PaperTable1Errors(), noise_, 1000 + f), Options());
    ASSERT_TRUE(r.model_check.has_value());
    if (!r.model_check->Flagged().empty()) ++false_alarms;
    for (const TermCheck& t : r.model_check->terms) {
      if (t.status != TermCheck::Status::kTested) continue;
      score_sum += t.score;
      ++scores;
    }
  }
  EXPECT_LE(false_alarms, kFlights * 2 / 100);
  EXPECT_EQ(scores, kFlights * 9);
  EXPECT_NEAR(score_sum / scores, 1.0, 0.15);
}

// The p-values and the family-wise threshold themselves, where a clean
// flight's false alarms are frequent enough to count: at a family-wise 0.2
// over the nine terms tested (Bonferroni: each at 0.2 / 9), at most 20 %
// of clean flights name a term (18 % were the tests independent); each
// term at 0.2 would name one in 1 - 0.8^9 = 87 %. Each tested term's p is
// uniform: the mean of the 900 is 0.5 +/- 0.01 (0.71 with a chi-square of 2
// degrees of freedom in place of 1). Found by the mutation audit of issue
// 25: the rate at 0.001 cannot tell either slip.
TEST_F(ModelCheckTest, AtAFamilyWiseTwentyPercentCleanFlightsNameATermAtThatRateAndEachPIsUniform) {
  constexpr int kFlights = 100;
  CalibrateOptions options = Options();
  options.model_check.family_p = 0.2;
  int false_alarms = 0, tested = 0;
  double p_sum = 0;
  for (int f = 0; f < kFlights; ++f) {
    const CalibrationResult r =
        Calibrate(testing::MakeProblem(cp_, poses_, testing::PaperTable1Errors(), noise_, 5000 + f), options);
    ASSERT_TRUE(r.model_check.has_value());
    EXPECT_NEAR(r.model_check->threshold_p * r.model_check->tested, 0.2, 1e-12);
    if (!r.model_check->Flagged().empty()) ++false_alarms;
    for (const TermCheck& t : r.model_check->terms) {
      if (t.status != TermCheck::Status::kTested) continue;
      p_sum += t.p_value;
      ++tested;
    }
  }
  // 0.2 plus 3 binomial sigmas (sqrt(0.2 0.8 / 100) = 0.04).
  EXPECT_LE(false_alarms, 32);
  EXPECT_GE(false_alarms, 4) << "a family-wise 0.2 that never fires is not 0.2";
  ASSERT_EQ(tested, kFlights * 9);
  // The terms of one flight share its noise, so their p's are correlated:
  // 0.05 is 5 sigma of independent ones, far below the 0.21 of the slip.
  EXPECT_NEAR(p_sum / tested, 0.5, 0.05);
}

TEST_F(ModelCheckTest, ANoiseModelWrongByAConstantFactorNamesNoTerm) {
  // The data three times as noisy as the noise model says: the raw g^2 / V
  // would be 9 chi-square(1), above the Bonferroni point (T > 15.1) for 19 %
  // of the nine terms (85 % of flights flagged); scaled by the variance
  // factor (~9) it is chi-square(1) again. 61 % of the sightings then lie
  // beyond the outlier threshold, so the check runs on all of them (the
  // kept ones are a truncated sample). 30 flights: at most 2 named (0.1 % each).
  geo::SightingNoise tripled;
  tripled.sigma = 3 * noise_.sigma;
  int named = 0;
  for (int f = 0; f < 30; ++f) {
    const CalibrationResult r =
        Calibrate(testing::MakeProblem(cp_, poses_, testing::PaperTable1Errors(), tripled, 3000 + f), Options());
    ASSERT_TRUE(r.model_check_all_sightings.has_value());
    // The sample variance factor of 3 x 440 chi-square terms: 9 +/- 9 sqrt(2 / 1320) = 9 +/- 0.35.
    EXPECT_NEAR(r.model_check_all_sightings->variance_factor, 9.0, 1.4);
    if (AnyWarning(r, "the model is missing a term")) ++named;
  }
  EXPECT_LE(named, 2);
}

TEST_F(ModelCheckTest, ARangeBiasTheRejectionWouldHideIsAModelFailureAndStillNamed) {
  // 3 m of range bias against a 0.5 m laser: the Huber solve finds most
  // sightings beyond the outlier threshold. That is a model failure, and the
  // check on every sighting with the plain loss names the term.
  geo::SensorVector truth = testing::PaperTable1Errors();
  geo::At(truth, Term::kRangeBias) = 3.0;
  const CalibrationResult r = Calibrate(testing::MakeProblem(cp_, poses_, truth, noise_, 13), Options());
  EXPECT_GT(r.nonlinear_summary->outliers.size(), r.solve_set.size() / 5);
  EXPECT_TRUE(AnyWarning(r, "is a model failure, not outliers"));
  ASSERT_TRUE(r.model_check_all_sightings.has_value());
  const TermCheck* b = r.model_check_all_sightings->Of(Term::kRangeBias);
  ASSERT_NE(b, nullptr);
  EXPECT_TRUE(b->flagged);
  EXPECT_NEAR(b->one_step_estimate, 3.0, 0.5);
  EXPECT_TRUE(AnyWarning(r, "range_bias_m: score"));
}

TEST_F(ModelCheckTest, WithoutMotionColumnsTheLatencyIsListedAsNotCheckedAndWhy) {
  CalibrationProblem p = testing::MakeProblem(cp_, poses_, testing::PaperTable1Errors(), noise_, 17);
  p.has_motion = false;
  const CalibrationResult r = Calibrate(p, Options());
  const TermCheck* dt = r.model_check->Of(Term::kTimeOffset);
  ASSERT_NE(dt, nullptr);
  EXPECT_EQ(dt->status, TermCheck::Status::kNeedsMotion);
  EXPECT_THAT(dt->why_not_tested, HasSubstr("no velocity and rate columns"));
  EXPECT_EQ(r.model_check->tested, 8);
}

TEST_F(ModelCheckTest, ATermTheEstimatedOnesCannotBeToldFromIsConfoundedNotTested) {
  // Level lines at one speed, no rates, no crab, no misalignment to turn
  // the lever arm: the latency moves every target along the track by v dt,
  // exactly as lever_arm_x_m does by l_x.
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < 40; ++k) {
    const double along = -5000 + 250.0 * k;
    poses.push_back(testing::MovingPose(frame_, along, 2500, 3000, 0, 0, 90, 50, 90, 0, 0));
    poses.push_back(testing::MovingPose(frame_, -along, -2500, 2000, 0, 0, 270, 50, 270, 0, 0));
  }
  CalibrateOptions o = Options();
  o.method = Method::kNonlinear;
  o.sensor.free = ParameterLayout({Term::kLeverArmX});
  const CalibrationResult r = Calibrate(testing::MakeProblem(cp_, poses, geo::SensorVector::Zero(), noise_, 19), o);
  const TermCheck* dt = r.model_check->Of(Term::kTimeOffset);
  ASSERT_NE(dt, nullptr);
  EXPECT_EQ(dt->status, TermCheck::Status::kConfounded) << dt->score << " " << dt->correlation;
  EXPECT_GT(dt->correlation, 0.9999995);
  EXPECT_EQ(dt->most_correlated_with, Term::kLeverArmX);
  EXPECT_THAT(dt->why_not_tested, HasSubstr("most with lever_arm_x_m"));
}

}  // namespace
}  // namespace eocal::calib
