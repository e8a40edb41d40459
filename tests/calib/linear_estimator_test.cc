#include "eocal/calib/estimators/linear_estimator.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "calib/synthetic.h"
#include "eocal/geo/model.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;
using Jet5 = ceres::Jet<double, 5>;

// The exact model's Jacobian of the target offset in NED with respect to
// the five angles at zero, every other term held at `held`, by automatic
// differentiation of the one model.
Eigen::Matrix<double, 3, 5> ExactJacobianAtZero(const geo::Sighting& s, const geo::SensorVector& held) {
  const Eigen::Vector3d p = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  geo::SensorVectorT<Jet5> terms = held.cast<Jet5>();
  for (int k = 0; k < 5; ++k) geo::At(terms, geo::kPaperAngles[k]) = Jet5(0.0, k);
  const geo::Vector3<Jet5> offset = geo::TargetOffsetInNed(
      geo::GeometryOf(s, p), geo::SensorModelT<Jet5>(terms, geo::TermSet().set()));
  Eigen::Matrix<double, 3, 5> j;
  for (int i = 0; i < 3; ++i) j.row(i) = offset[i].v.transpose();
  return j;
}

TEST(PaperLinearBlock, XEqualsTheExactModelsJacobianAtZeroAnglesWithEveryOtherTermHeld) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr double kRelativeTolerance = 1e-9;
  for (int trial = 0; trial < 200; ++trial) {
    geo::Sighting s;
    s.lat_rad = 80 * kRadPerDeg * u(rng);
    s.lon_rad = 180 * kRadPerDeg * u(rng);
    s.height_m = 3000 + 2000 * u(rng);
    s.roll_rad = 30 * kRadPerDeg * u(rng);
    s.pitch_rad = 10 * kRadPerDeg * u(rng);
    s.yaw_rad = 180 * kRadPerDeg * u(rng);
    s.gimbal_azimuth_rad = 180 * kRadPerDeg * u(rng);
    s.gimbal_pitch_rad = 90 * kRadPerDeg * (1 + u(rng));
    s.range_m = 6000 + 3000 * u(rng);
    s.vel_north_mps = 60 * u(rng), s.vel_east_mps = 60 * u(rng), s.vel_down_mps = 2 * u(rng);
    s.roll_rate_rps = 5 * kRadPerDeg * u(rng), s.pitch_rate_rps = kRadPerDeg * u(rng);
    s.yaw_rate_rps = 3 * kRadPerDeg * u(rng);
    // Half the draws with the paper's model, half with every other term held.
    geo::SensorVector held = geo::SensorVector::Zero();
    if (trial % 2) {
      for (const geo::TermInfo& t : geo::kTerms) geo::At(held, t.term) = 3 * t.typical * u(rng);
    }
    const Eigen::Vector3d p = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
    const LinearBlock block = PaperLinearBlock(s, p, p, held);
    const Eigen::Matrix<double, 3, 5> exact = ExactJacobianAtZero(s, held);
    EXPECT_LE((block.x - exact).norm(), kRelativeTolerance * exact.norm()) << "trial " << trial;
  }
}

TEST(PaperLinearBlock, YIsTheMisfitOfTheUncorrectedModel) {
  // With the control point exactly where the uncorrected model puts the
  // target, y = 0; displaced by D metres north, y = (D, 0, 0).
  geo::Sighting s;
  s.lat_rad = 45 * kRadPerDeg;
  s.lon_rad = 125 * kRadPerDeg;
  s.height_m = 3000;
  s.gimbal_pitch_rad = 40 * kRadPerDeg;
  s.gimbal_azimuth_rad = 70 * kRadPerDeg;
  s.range_m = 4000;
  const Eigen::Vector3d p = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const Eigen::Vector3d t = geo::TargetInEcef(s, p, geo::SensorModel{});
  EXPECT_LT(PaperLinearBlock(s, p, t).y.norm(), 1e-6);
  const Eigen::Vector3d north_in_ecef = geo::EcefFromNed(s.lat_rad, s.lon_rad).col(0);
  EXPECT_TRUE(PaperLinearBlock(s, p, t + 12.0 * north_in_ecef).y.isApprox(Eigen::Vector3d(12, 0, 0), 1e-9));
  // With a held range bias, where the biased model puts the target is y = 0 too.
  geo::SensorVector held = geo::SensorVector::Zero();
  geo::At(held, geo::Term::kRangeBias) = 4.0;
  const Eigen::Vector3d biased = geo::TargetInEcef(s, p, geo::SensorModelFrom(held));
  EXPECT_LT(PaperLinearBlock(s, p, biased, held).y.norm(), 1e-6);
}

TEST(EstimateLinear, RecoversNoiseFreeErrorsUpToTheSmallAngleBias) {
  const Target cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  const geo::SensorVector truth = testing::PaperTable1Errors();
  geo::SightingNoise no_noise;
  no_noise.sigma.setZero();
  const CalibrationProblem problem =
      testing::MakeProblem(cp, testing::WellPosedPoses(frame), truth, no_noise, 1);
  const LinearSummary linear = EstimateLinear(problem, geo::SightingNoise());
  EXPECT_EQ(linear.rank, 5);
  // Dropped second-order terms are ~ |d|^2 ~ (0.3 deg)^2 = 2.7e-5 rad
  // (0.0016 deg) relative to the first-order ones.
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(linear.angles_rad[k], geo::At(truth, geo::kPaperAngles[k]), 0.005 * kRadPerDeg)
        << geo::KeyOf(geo::kPaperAngles[k]);
  }
}

}  // namespace
}  // namespace eocal::calib
