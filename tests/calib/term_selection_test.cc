// --estimate auto: the terms the data call for and determine, and no others.
#include "eocal/calib/pipeline/term_selection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calib/synthetic.h"

namespace eocal::calib {
namespace {

using geo::Term;

TEST(EstimateAutomatically, ALatencyAndARangeBiasArePickedBothAndNothingElse) {
  const Target cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  geo::SensorVector truth = testing::PaperTable1Errors();
  geo::At(truth, Term::kTimeOffset) = 0.050;
  geo::At(truth, Term::kRangeBias) = 2.0;
  CalibrationProblem p =
      testing::MakeProblem(cp, testing::EveryTermPoses(frame), truth, testing::ModernNoise(), 23);
  // Every fifth sighting held out, to judge each step by.
  for (std::size_t i = 0; i < p.observations.size(); ++i) p.observations[i].route.assign(1, i % 5 ? 'S' : 'V');
  CalibrateOptions options;
  options.noise = testing::ModernNoise();
  options.holdout_routes = {"V"};
  const AutoEstimate a = EstimateAutomatically(p, options);

  std::vector<Term> expected(geo::kPaperAngles.begin(), geo::kPaperAngles.end());
  expected.push_back(Term::kRangeBias);
  expected.push_back(Term::kTimeOffset);
  EXPECT_EQ(a.result.chosen().layout.terms(), ParameterLayout(expected).terms())
      << a.result.chosen().layout.Keys();
  ASSERT_EQ(a.path.size(), 3u);
  EXPECT_TRUE(a.path[0].start);
  EXPECT_TRUE(a.refused.empty()) << a.refused.front();
  // Each step lowers the held-out error; at the end it is the noise's.
  EXPECT_LT(a.path[1].holdout_after.rms_m, a.path[0].holdout_after.rms_m);
  EXPECT_LT(a.path[2].holdout_after.rms_m, a.path[1].holdout_after.rms_m);
  // Both recovered within 3 sigma, and the check then names nothing.
  const EstimateReport& r = a.result.chosen();
  for (const Term t : {Term::kTimeOffset, Term::kRangeBias}) {
    const int i = r.layout.IndexOf(t);
    EXPECT_NEAR(geo::At(r.values, t), geo::At(truth, t), 3 * std::sqrt(r.covariance(i, i))) << geo::KeyOf(t);
  }
  EXPECT_TRUE(a.result.model_check->Flagged().empty());
}

TEST(EstimateAutomatically, OnACleanFlightItAddsNothing) {
  const Target cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  const CalibrationProblem p = testing::MakeProblem(cp, testing::EveryTermPoses(frame), testing::PaperTable1Errors(),
                                                    testing::ModernNoise(), 29);
  CalibrateOptions options;
  options.noise = testing::ModernNoise();
  const AutoEstimate a = EstimateAutomatically(p, options);
  EXPECT_EQ(a.path.size(), 1u);
  EXPECT_EQ(a.result.chosen().layout, ParameterLayout::PaperAngles());
}

// A term the model check calls for that, once solved, falls in a weak
// direction is refused, saying with what. Lines flown at a crawl (a twentieth
// of the speed: 2 and 4 m/s) at today's noise: a half-second latency moves
// the targets enough to be called for, but its 1-sigma once estimated
// exceeds its characteristic size (5 ms). Found by the mutation audit of
// issue 25: no test reached this branch.
TEST(EstimateAutomatically, ATermThatOnceSolvedIsPoorlyDeterminedIsRefusedWithWhatItIsConfusedWith) {
  const Target cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  std::vector<geo::Sighting> poses = testing::EveryTermPoses(frame, 20, 0);
  for (geo::Sighting& s : poses) {
    s.vel_north_mps *= 0.05, s.vel_east_mps *= 0.05, s.roll_rate_rps *= 0.05, s.yaw_rate_rps *= 0.05;
  }
  geo::SensorVector truth = testing::PaperTable1Errors();
  geo::At(truth, Term::kTimeOffset) = 0.5;
  const CalibrationProblem p = testing::MakeProblem(cp, poses, truth, testing::ModernNoise(), 41);
  CalibrateOptions options;
  options.noise = testing::ModernNoise();
  const AutoEstimate a = EstimateAutomatically(p, options);
  std::string refused;
  for (const std::string& r : a.refused) refused += r + "\n";
  EXPECT_THAT(refused, ::testing::HasSubstr("time_offset_s: called for (score "));
  EXPECT_THAT(refused, ::testing::HasSubstr("once estimated, poorly separated from"));
  EXPECT_FALSE(a.result.chosen().layout.Contains(Term::kTimeOffset)) << a.result.chosen().layout.Keys();
}

}  // namespace
}  // namespace eocal::calib
