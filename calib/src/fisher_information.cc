#include "eocal/calib/fisher_information.h"

#include <Eigen/Cholesky>
#include <memory>

#include "eocal/calib/control_point_residual.h"

namespace eocal::calib {

Matrix5d FisherInformation(const CalibrationProblem& problem,
                           const std::vector<Eigen::Matrix3d>& covariances,
                           const geo::InstallationErrors& errors_rad) {
  std::vector<geo::EnuFrame> frames;
  for (const ControlPoint& p : problem.control_points) frames.emplace_back(p.position);
  Matrix5d information = Matrix5d::Zero();
  const double* parameters[] = {errors_rad.data()};
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const Observation& o = problem.observations[i];
    const geo::EnuFrame& frame = frames[o.control_point];
    const Eigen::Matrix3d l = Eigen::LLT<Eigen::Matrix3d>(covariances[i]).matrixL();
    const Eigen::Matrix3d sqrt_information =
        l.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
    const Eigen::Vector3d platform =
        geo::EcefFromGeodetic({o.sighting.lat_rad, o.sighting.lon_rad, o.sighting.height_m});
    const std::unique_ptr<ceres::CostFunction> cost(ControlPointResidual::Create(
        geo::GeometryOf(o.sighting, platform), frame.ecef_from_enu().transpose(),
        frame.origin_in_ecef_m(), sqrt_information, problem.lever_arm_in_body_m));
    Eigen::Vector3d r;
    Eigen::Matrix<double, 3, geo::kNumParameters, Eigen::RowMajor> j =
        Eigen::Matrix<double, 3, geo::kNumParameters, Eigen::RowMajor>::Zero();
    double* jacobians[] = {j.data()};
    cost->Evaluate(parameters, r.data(), jacobians);
    information.noalias() += j.transpose() * j;
  }
  return information;
}

}  // namespace eocal::calib
