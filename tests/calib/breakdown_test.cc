// How much contamination each estimator survives (calib/README.md and the
// README's Reliability section quote these figures).
#include <gtest/gtest.h>

#include <random>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {
namespace {

enum class Corruption { kShortRange, kWrongPoint };

// Largest |estimate - truth| / sigma over the five angles with `fraction` of
// the sightings corrupted.
double WorstSigmas(Corruption kind, double fraction, Loss loss) {
  const Target cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  const geo::SensorVector truth = testing::PaperTable1Errors();
  const std::vector<geo::Sighting> poses = testing::WellPosedPoses(frame, 40);
  CalibrationProblem p = testing::MakeProblem(cp, poses, truth, geo::SightingNoise(), 91);
  std::mt19937_64 rng(92);
  std::uniform_real_distribution<double> u(0, 1), shortfall(200, 800);
  // One object 80 m from the point that the tracker locks onto instead.
  const Eigen::Vector3d wrong = frame.EcefFromEnu({80 * std::sin(0.7), 80 * std::cos(0.7), 0});
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    if (u(rng) >= fraction) continue;
    geo::Sighting& s = p.observations[i].sighting;
    if (kind == Corruption::kShortRange) {
      s.range_m -= shortfall(rng);
    } else {
      s = SightingOf(poses[i], wrong, truth);
      std::mt19937_64 noise(i);
      AddNoise(geo::SightingNoise(), noise, s);
    }
  }
  CalibrateOptions options;
  options.nonlinear.loss = loss;
  const CalibrationResult r = Calibrate(p, options);
  double worst = 0;
  for (int k = 0; k < r.nonlinear->layout.size(); ++k) {
    const geo::Term t = r.nonlinear->layout.term(k);
    worst = std::max(worst, std::abs(geo::At(r.nonlinear->values, t) - geo::At(truth, t)) /
                                std::sqrt(r.nonlinear->covariance(k, k)));
  }
  return worst;
}

TEST(Breakdown, RobustSolvesStayWithinThreeSigmaWithThirtyPercentCorrupted) {
  for (const Corruption kind : {Corruption::kShortRange, Corruption::kWrongPoint}) {
    for (const Loss loss : {Loss::kHuber, Loss::kCauchy}) {
      EXPECT_LT(WorstSigmas(kind, 0.3, loss), 3.0)
          << (kind == Corruption::kShortRange ? "short ranges" : "wrong point") << ", " << LossName(loss);
    }
  }
  // Without a robust loss a wrong point tracked 30 % of the time is fatal.
  EXPECT_GT(WorstSigmas(Corruption::kWrongPoint, 0.3, Loss::kNone), 3.0);
}

TEST(Breakdown, FractionAtWhichEachEstimatorBreaksDown) {
  // Recorded as test properties (--gtest_output=json), and asserted as the
  // README quotes them: both robust losses hold to 50 % of either kind, and
  // plain least squares breaks at 10 % of wrong-point sightings and 40 % of
  // short ranges.
  for (const Corruption kind : {Corruption::kShortRange, Corruption::kWrongPoint}) {
    for (const Loss loss : {Loss::kNone, Loss::kHuber, Loss::kCauchy}) {
      double breaks_at = 0;  // 0: holds to 50 %
      for (const double f : {0.1, 0.2, 0.3, 0.4, 0.5}) {
        if (WorstSigmas(kind, f, loss) > 3.0) {
          breaks_at = f;
          break;
        }
      }
      const std::string name = std::string(kind == Corruption::kShortRange ? "short_range_" : "wrong_point_") +
                               LossName(loss);
      RecordProperty(name, std::to_string(breaks_at));
      const double quoted = loss != Loss::kNone ? 0.0 : kind == Corruption::kWrongPoint ? 0.1 : 0.4;
      EXPECT_EQ(breaks_at, quoted) << name;
    }
  }
}

}  // namespace
}  // namespace eocal::calib
