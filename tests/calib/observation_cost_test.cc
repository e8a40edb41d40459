// The observations' Ceres costs: derivatives against Ceres' gradient
// checker for every block size, the dynamic-size fallback equal to the
// fixed sizes, and what each block does to the residual.
#include "eocal/calib/residuals/observation_cost.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>

#include "calib/cost_checks.h"
#include "calib/synthetic.h"
#include "eocal/calib/simulate/simulation.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

class ObservationCostTest : public ::testing::Test {
 protected:
  Target cp_ = testing::PaperSimulationPoint();
  geo::EnuFrame frame_{cp_.position};
  TargetFrame target_{frame_.ecef_from_enu().transpose(), frame_.origin_in_ecef_m()};
  geo::SensorVector truth_ = testing::PaperTable1Errors();

  // A ranged sighting `s` of the test's target, whitened by `w`.
  std::unique_ptr<ceres::CostFunction> CostOf(const geo::Sighting& s, const SensorBlock& sensor,
                                              const Eigen::Matrix3d& w, bool adjusted, bool dynamic = false) const {
    PreparedObservations one;
    one.kind = {ObservationKind::kRangedSighting};
    one.geometry = {geo::GeometryOf(s, geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m}))};
    one.sqrt_information = {w};
    one.target = {0};
    one.frames = {target_};
    return std::unique_ptr<ceres::CostFunction>(MakeObservationCost(one, 0, sensor, adjusted, dynamic));
  }
};

TEST_F(ObservationCostTest, AutomaticDerivativesPassCeresGradientCheckerForEveryBlockSize) {
  const std::vector<geo::Sighting> poses = testing::WellPosedPoses(frame_, 6);
  Eigen::Matrix3d w;
  w << 0.1, 0, 0, 0.01, 0.08, 0, -0.02, 0.03, 0.12;
  // Every term at a few of its characteristic sizes.
  geo::SensorVector held = truth_;
  for (const geo::TermInfo& t : geo::kTerms) {
    if (!t.paper_angle) geo::At(held, t.term) = (geo::IndexOf(t.term) % 3 - 1.2) * 3 * t.typical;
  }
  // Every number of free terms from one to all of them (i * 5 mod 14 visits
  // each term once), with and without a target block.
  for (int k = 1; k <= geo::kNumTerms; ++k) {
    std::vector<geo::Term> free;
    for (int i = 0; i < k; ++i) free.push_back(geo::kTerms[(i * 5) % geo::kNumTerms].term);
    const SensorBlock sensor(ParameterLayout(free), held);
    ASSERT_EQ(sensor.layout.size(), k);
    for (const bool adjusted : {false, true}) {
      for (std::size_t n = 0; n < poses.size(); n += 5) {
        geo::Sighting pose = poses[n];
        pose.vel_north_mps = 40, pose.vel_east_mps = -25, pose.vel_down_mps = 1;
        pose.roll_rate_rps = 0.03, pose.pitch_rate_rps = -0.01, pose.yaw_rate_rps = 0.02;
        const geo::Sighting s = SightingOf(pose, frame_.origin_in_ecef_m(), held);
        const std::unique_ptr<ceres::CostFunction> cost = CostOf(s, sensor, w, adjusted);
        const Eigen::VectorXd at = sensor.layout.Gather(held * 0.7);
        const Eigen::Vector3d offset(0.3, -0.2, 0.1);
        std::vector<const double*> parameters = {at.data()};
        if (adjusted) parameters.push_back(offset.data());
        testing::ExpectJacobiansMatchNumericDifferences(*cost, parameters,
                                                        sensor.layout.Keys() + (adjusted ? " + target" : ""));
      }
    }
  }
}

TEST_F(ObservationCostTest, IsZeroAtTheTruthForANoiseFreeSightingAndTensOfMetresBefore) {
  const geo::Sighting s = SightingOf(testing::PoseAt(frame_, 3000, 1000, 3000, 5, 2, 40),
                                     frame_.origin_in_ecef_m(), truth_);
  const SensorBlock sensor(ParameterLayout::PaperAngles(), geo::SensorVector::Zero());
  const std::unique_ptr<ceres::CostFunction> cost = CostOf(s, sensor, Eigen::Matrix3d::Identity(), false);
  const Eigen::VectorXd at_truth = sensor.layout.Gather(truth_);
  const double* parameters[] = {at_truth.data()};
  Eigen::Vector3d r;
  ASSERT_TRUE(cost->Evaluate(parameters, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-6);  // metres, identity whitening
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(5);
  const double* before[] = {zero.data()};
  ASSERT_TRUE(cost->Evaluate(before, r.data(), nullptr));
  EXPECT_GT(r.norm(), 10.0);  // the uncorrected model misses by tens of metres
}

TEST_F(ObservationCostTest, HeldTermsAreAppliedAndAnAdjustedTargetMovesTheReference) {
  // With every angle held at the truth and only one free, the residual at
  // that one's true value is zero; a target block shifted by d (ENU) changes
  // the whitened residual by -W d.
  const geo::Sighting s = SightingOf(testing::PoseAt(frame_, -2000, 2500, 3000, -3, 1, 200),
                                     frame_.origin_in_ecef_m(), truth_);
  const SensorBlock sensor(ParameterLayout({geo::Term::kGimbalPitch}), truth_);
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity() * 0.5;
  const std::unique_ptr<ceres::CostFunction> fixed = CostOf(s, sensor, w, false);
  const std::unique_ptr<ceres::CostFunction> adjusted = CostOf(s, sensor, w, true);
  const double gimbal_pitch = geo::At(truth_, geo::Term::kGimbalPitch);
  const Eigen::Vector3d d(1.5, -2.0, 0.25);
  const double* fixed_parameters[] = {&gimbal_pitch};
  const double* adjusted_parameters[] = {&gimbal_pitch, d.data()};
  Eigen::Vector3d r_fixed, r_adjusted;
  ASSERT_TRUE(fixed->Evaluate(fixed_parameters, r_fixed.data(), nullptr));
  ASSERT_TRUE(adjusted->Evaluate(adjusted_parameters, r_adjusted.data(), nullptr));
  EXPECT_LT(r_fixed.norm(), 1e-6);
  EXPECT_LT((r_adjusted - (r_fixed - w * d)).norm(), 1e-6);
}

// The dynamic-size fallback (a block size the build has no fixed-size code
// for) gives the fixed sizes' residuals and Jacobians, to rounding.
TEST_F(ObservationCostTest, TheDynamicSizeFallbackAgreesWithEveryFixedSize) {
  ASSERT_EQ(LargestFixedBlockSize(), geo::kNumTerms);
  Eigen::Matrix3d w;
  w << 0.1, 0, 0, 0.01, 0.08, 0, -0.02, 0.03, 0.12;
  geo::SensorVector held = truth_;
  for (const geo::TermInfo& t : geo::kTerms) {
    if (!t.paper_angle) geo::At(held, t.term) = (geo::IndexOf(t.term) % 3 - 1.2) * 3 * t.typical;
  }
  geo::Sighting pose = testing::PoseAt(frame_, 2500, -1500, 3200, 6, 2, 130);
  pose.vel_north_mps = 30, pose.vel_east_mps = 45, pose.yaw_rate_rps = 0.02;
  const geo::Sighting s = SightingOf(pose, frame_.origin_in_ecef_m(), held);
  for (int k = 1; k <= geo::kNumTerms; ++k) {
    std::vector<geo::Term> free;
    for (int i = 0; i < k; ++i) free.push_back(geo::kTerms[(i * 5) % geo::kNumTerms].term);
    const SensorBlock sensor(ParameterLayout(free), held);
    const Eigen::VectorXd at = sensor.layout.Gather(held * 0.7);
    const Eigen::Vector3d offset(0.3, -0.2, 0.1);
    const double* parameters[] = {at.data(), offset.data()};
    Eigen::Vector3d r_fixed, r_dynamic;
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> j_fixed(3, k), j_dynamic(3, k);
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> t_fixed, t_dynamic;
    double* fixed_jacobians[] = {j_fixed.data(), t_fixed.data()};
    double* dynamic_jacobians[] = {j_dynamic.data(), t_dynamic.data()};
    ASSERT_TRUE(CostOf(s, sensor, w, true)->Evaluate(parameters, r_fixed.data(), fixed_jacobians));
    ASSERT_TRUE(CostOf(s, sensor, w, true, /*dynamic=*/true)->Evaluate(parameters, r_dynamic.data(), dynamic_jacobians));
    // (The fixed size takes the residual from its Jets' values, the
    // fallback from a plain evaluation: the same arithmetic but for the
    // compiler's choices, so equal to rounding, not to the bit.)
    EXPECT_LE((r_fixed - r_dynamic).norm(), 1e-13 * r_fixed.norm()) << k;
    EXPECT_LE((j_fixed - j_dynamic).norm(), 1e-12 * j_fixed.norm()) << k;
    EXPECT_EQ(t_fixed, t_dynamic) << k;
  }
}

}  // namespace
}  // namespace eocal::calib
