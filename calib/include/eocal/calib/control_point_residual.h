// The Ceres residual of one sighting of a control point.
//
//   r = W * E^T * (target_in_ecef(d) - control_point_in_ecef)        (3 values, whitened)
//
// target_in_ecef(d) is the one model (geo::TargetInEcef) with the five
// installation errors d (radians) applied as exact rotations; E is the
// east-north-up axes at the control point (columns, in ECEF), so E^T(...) is
// the geo-location error in metres east, north and up; W is the upper
// triangular square-root information of that error, W^T W = S^-1, with S its
// 3x3 covariance propagated from the input noise (calib/noise_model.h) plus
// the control point's survey variance. The squared norm of r is the error's
// Mahalanobis distance, chi-square with 3 degrees of freedom when the noise
// model is right.
//
// Parameter block: d[5] = {pos_yaw, pos_pitch, pos_roll, gimbal_azimuth,
// gimbal_pitch}, radians (geo::Parameter order).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>

#include "eocal/geo/installation_errors.h"
#include "eocal/geo/model.h"

namespace eocal::calib {

class ControlPointResidual {
 public:
  /// `geometry`: the sighting's measurements (geo::GeometryOf);
  /// `enu_from_ecef`, `control_point_in_ecef_m`: the point's local frame;
  /// `sqrt_information`: W above (1/m); `lever_arm_in_body_m`: metres.
  ControlPointResidual(const geo::SightingGeometry<double>& geometry,
                       const Eigen::Matrix3d& enu_from_ecef,
                       const Eigen::Vector3d& control_point_in_ecef_m,
                       const Eigen::Matrix3d& sqrt_information,
                       const Eigen::Vector3d& lever_arm_in_body_m)
      : geometry_(geometry),
        enu_from_ecef_(enu_from_ecef),
        control_point_in_ecef_m_(control_point_in_ecef_m),
        sqrt_information_(sqrt_information),
        lever_arm_in_body_m_(lever_arm_in_body_m) {}

  template <typename T>
  bool operator()(const T* const errors_rad, T* residuals) const {
    const geo::Vector3<T> target_in_ecef =
        geo::TargetInEcef(geometry_, geo::MisalignmentFrom(errors_rad), lever_arm_in_body_m_);
    // Subtract before rotating: the difference is small, the positions are not.
    const geo::Vector3<T> error_in_ecef = target_in_ecef - control_point_in_ecef_m_;
    const geo::Vector3<T> error_in_enu = enu_from_ecef_ * error_in_ecef;
    Eigen::Map<geo::Vector3<T>> r(residuals);
    r = sqrt_information_ * error_in_enu;
    return true;
  }

  static ceres::CostFunction* Create(const geo::SightingGeometry<double>& geometry,
                                     const Eigen::Matrix3d& enu_from_ecef,
                                     const Eigen::Vector3d& control_point_in_ecef_m,
                                     const Eigen::Matrix3d& sqrt_information,
                                     const Eigen::Vector3d& lever_arm_in_body_m) {
    return new ceres::AutoDiffCostFunction<ControlPointResidual, 3, geo::kNumParameters>(
        new ControlPointResidual(geometry, enu_from_ecef, control_point_in_ecef_m,
                                 sqrt_information, lever_arm_in_body_m));
  }

 private:
  geo::SightingGeometry<double> geometry_;
  Eigen::Matrix3d enu_from_ecef_;
  Eigen::Vector3d control_point_in_ecef_m_;
  Eigen::Matrix3d sqrt_information_;
  Eigen::Vector3d lever_arm_in_body_m_;
};

}  // namespace eocal::calib
