#include "eocal/calib/control_point_residual.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>

#include "calib/synthetic.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

TEST(ControlPointResidual, AutomaticDerivativesPassCeresGradientChecker) {
  const ControlPoint cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  const std::vector<geo::Sighting> poses = testing::WellPosedPoses(frame, 6);
  const geo::InstallationErrors truth = testing::PaperTable1Errors();
  Eigen::Matrix3d w;
  w << 0.1, 0, 0, 0.01, 0.08, 0, -0.02, 0.03, 0.12;
  for (const geo::Sighting& pose : poses) {
    const geo::Sighting s =
        SightingOf(pose, geo::EcefFromGeodetic(cp.position), truth, Eigen::Vector3d(0.2, 0, -0.3));
    const Eigen::Vector3d p = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
    std::unique_ptr<ceres::CostFunction> cost(ControlPointResidual::Create(
        geo::GeometryOf(s, p), frame.ecef_from_enu().transpose(), frame.origin_in_ecef_m(), w,
        Eigen::Vector3d(0.2, 0, -0.3)));
    ceres::NumericDiffOptions numeric;
    const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
    ceres::GradientChecker checker(cost.get(), no_manifolds, numeric);
    ceres::GradientChecker::ProbeResults results;
    geo::InstallationErrors at = truth * 0.7;
    const double* parameters[] = {at.data()};
    EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;
  }
}

TEST(ControlPointResidual, IsZeroAtTheTruthForANoiseFreeSighting) {
  const ControlPoint cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  const geo::InstallationErrors truth = testing::PaperTable1Errors();
  const geo::Sighting s = SightingOf(testing::PoseAt(frame, 3000, 1000, 3000, 5, 2, 40),
                                     frame.origin_in_ecef_m(), truth);
  const Eigen::Vector3d p = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  std::unique_ptr<ceres::CostFunction> cost(ControlPointResidual::Create(
      geo::GeometryOf(s, p), frame.ecef_from_enu().transpose(), frame.origin_in_ecef_m(),
      Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
  const double* parameters[] = {truth.data()};
  Eigen::Vector3d r;
  ASSERT_TRUE(cost->Evaluate(parameters, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-6);  // metres, identity whitening
  const geo::InstallationErrors zero = geo::InstallationErrors::Zero();
  const double* before[] = {zero.data()};
  ASSERT_TRUE(cost->Evaluate(before, r.data(), nullptr));
  EXPECT_GT(r.norm(), 10.0);  // the uncorrected model misses by tens of metres
}

}  // namespace
}  // namespace eocal::calib
