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

}  // namespace
}  // namespace eocal::calib
