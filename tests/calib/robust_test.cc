// Outliers: how each kind moves each estimator (calib/README.md summarises).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <set>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/residuals/noise_model.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

class Robust : public ::testing::Test {
 protected:
  Target cp_ = testing::PaperSimulationPoint();
  geo::EnuFrame frame_{cp_.position};
  geo::SensorVector truth_ = testing::PaperTable1Errors();
  geo::SightingNoise noise_;

  static CalibrateOptions WithLoss(Loss loss) {
    CalibrateOptions o;
    o.method = Method::kBoth;
    o.nonlinear.loss = loss;
    return o;
  }

  // Largest |estimate - truth| / sigma over the five angles.
  double WorstSigmas(const EstimateReport& r) const {
    double worst = 0;
    for (int k = 0; k < r.layout.size(); ++k) {
      const geo::Term t = r.layout.term(k);
      worst = std::max(worst, std::abs(geo::At(r.values, t) - geo::At(truth_, t)) /
                                  std::sqrt(r.covariance(k, k)));
    }
    return worst;
  }

  static std::set<std::size_t> Listed(const CalibrationResult& r) {
    std::set<std::size_t> listed;
    for (const Outlier& o : r.nonlinear_summary->outliers) listed.insert(o.observation);
    return listed;
  }
};

TEST_F(Robust, HuberWeighsASightingBetweenItsScaleAndTheRejectionThresholdByScaleOverResidual) {
  // Noise-free sightings of the truth, then one range lengthened so that
  // that sighting's whitened residual at the truth is r0 = 3.5: above
  // Huber's scale a = 3, below the rejection threshold sqrt(16.266) = 4.03,
  // so both solves keep it. Plain least squares gives it full weight;
  // Huber, at convergence, the weight w = a / r of its final residual r <=
  // r0. With H the rest's information and J'J the sighting's, the shifts
  // from the truth are w (H + w J'J)^-1 J'r and (H + J'J)^-1 J'r, so
  // Huber's is between w and 1 times the plain one's, near w for a point of
  // small leverage: 3 / 3.5 = 0.86 (this test whitens at the truth, the
  // solve where it starts: 5 % allowed for that). Huber replaced by no loss
  // gives exactly 1.
  geo::SightingNoise none;
  none.sigma.setZero();
  CalibrationProblem p = testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), truth_, none, 1);
  const std::size_t i = p.observations.size() / 3;
  const std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(p, noise_, truth_);
  const geo::Sighting& s = p.observations[i].sighting;
  const Eigen::Vector3d platform = frame_.EnuFromEcef(geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m}));
  const Eigen::Vector3d along = -platform.normalized();  // toward the point, the frame's origin
  const double per_metre = std::sqrt(along.dot(covariances[i].ldlt().solve(along)));
  constexpr double kResidual = 3.5;
  p.observations[i].sighting.range_m += kResidual / per_metre;
  const CalibrationResult huber = calib::Calibrate(p, WithLoss(Loss::kHuber));
  const CalibrationResult plain = calib::Calibrate(p, WithLoss(Loss::kNone));
  ASSERT_TRUE(huber.nonlinear && plain.nonlinear);
  EXPECT_TRUE(Listed(huber).empty()) << "below the threshold: kept";
  const Eigen::VectorXd truth = testing::Angles(truth_);
  const double huber_shift = (testing::Angles(huber.nonlinear->values) - truth).norm();
  const double plain_shift = (testing::Angles(plain.nonlinear->values) - truth).norm();
  ASSERT_GT(plain_shift, 1e-6) << "the sighting must move the plain solve";
  EXPECT_GT(huber_shift / plain_shift, 3.0 / (1.05 * kResidual));
  EXPECT_LT(huber_shift / plain_shift, 0.95);
}

TEST_F(Robust, ShortLaserRangesAreListedAndHuberStaysWithinThreeSigma) {
  // 10 % of the ranges 200-800 m short: the laser hit something nearer.
  CalibrationProblem p = testing::MakeProblem(cp_, testing::WellPosedPoses(frame_), truth_, noise_, 51);
  std::mt19937_64 rng(52);
  std::uniform_real_distribution<double> shortfall(200, 800);
  std::set<std::size_t> corrupted;
  for (std::size_t i = 0; i < p.observations.size(); i += 10) {
    p.observations[i].sighting.range_m -= shortfall(rng);
    corrupted.insert(i);
  }
  const CalibrationResult huber = calib::Calibrate(p, WithLoss(Loss::kHuber));
  EXPECT_LT(WorstSigmas(*huber.nonlinear), 3.0);
  const std::set<std::size_t> listed = Listed(huber);
  std::size_t found = 0;
  for (const std::size_t i : corrupted) found += listed.count(i);
  EXPECT_GE(found, 0.9 * corrupted.size());
  const CalibrationResult plain = calib::Calibrate(p, WithLoss(Loss::kNone));
  RecordProperty("plain_worst_sigmas", std::to_string(WorstSigmas(*plain.nonlinear)));
  RecordProperty("linear_worst_sigmas", std::to_string(WorstSigmas(*plain.linear)));
  RecordProperty("huber_worst_sigmas", std::to_string(WorstSigmas(*huber.nonlinear)));
}

TEST_F(Robust, SightingsOfAWrongPointAreListedAndRobustLossesStayWithinThreeSigma) {
  // 5 % of the sightings aimed at one point 80 m from the control point (the
  // tracker locked onto something else there: a hut, a tree).
  const std::vector<geo::Sighting> poses = testing::WellPosedPoses(frame_, 40);
  CalibrationProblem p = testing::MakeProblem(cp_, poses, truth_, noise_, 61);
  const double b = 40 * kRadPerDeg;
  const Eigen::Vector3d wrong = frame_.EcefFromEnu({80 * std::sin(b), 80 * std::cos(b), 0});
  std::set<std::size_t> corrupted;
  for (std::size_t i = 0; i < p.observations.size(); i += 20) {
    p.observations[i].sighting = SightingOf(poses[i], wrong, truth_);
    std::mt19937_64 noise_rng(i);
    AddNoise(noise_, noise_rng, p.observations[i].sighting);
    corrupted.insert(i);
  }
  const std::size_t clean = p.observations.size() - corrupted.size();
  for (const Loss loss : {Loss::kHuber, Loss::kCauchy}) {
    const CalibrationResult r = calib::Calibrate(p, WithLoss(loss));
    EXPECT_LT(WorstSigmas(*r.nonlinear), 3.0) << LossName(loss);
    const std::set<std::size_t> listed = Listed(r);
    std::size_t found = 0, false_alarms = 0;
    for (const std::size_t i : listed) (corrupted.count(i) ? found : false_alarms)++;
    EXPECT_GE(found, 0.8 * corrupted.size()) << LossName(loss);
    EXPECT_LE(false_alarms, 0.02 * clean) << LossName(loss);
    RecordProperty(std::string(LossName(loss)) + "_worst_sigmas",
                   std::to_string(WorstSigmas(*r.nonlinear)));
  }
  const CalibrationResult plain = calib::Calibrate(p, WithLoss(Loss::kNone));
  RecordProperty("plain_worst_sigmas", std::to_string(WorstSigmas(*plain.nonlinear)));
  RecordProperty("linear_worst_sigmas", std::to_string(WorstSigmas(*plain.linear)));
}

}  // namespace
}  // namespace eocal::calib
