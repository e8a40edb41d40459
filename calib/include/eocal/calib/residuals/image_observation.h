// A target's position in an image from the payload's camera: the third
// kind of observation.
//
//   p = ecef_from_view(terms)^T (reference_in_ecef - view_origin(terms))     (the target in the imaging frame V)
//   e = f [p_x / p_z, p_y / p_z] - [x, y] + A offset_enu                     (2 rows, pixels)
//
// ecef_from_view and its origin are the one model's imaging frame
// (geo::CorrectedViewInEcef: every term but the laser's), f the lens's
// focal length in pixels and (x, y) the measured position from the
// principal point along V's X and Y axes. The target's offset enters
// through A = de/d(offset) at the logged geometry, fixed when the
// observations are prepared (its change with the terms is a part in 10^3
// of an offset of centimetres). The covariance is the pixel's own sigma
// plus the input noise of the pose and the encoders, propagated as a
// sighting at the target's distance and seen across the image:
//   sigma_px^2 I + (f / z)^2 X^T S X,  X the image axes (east-north-up).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "eocal/calib/residuals/angle_only_sighting.h"
#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/residuals/observation_kind.h"
#include "eocal/calib/residuals/prepared_observations.h"
#include "eocal/geo/model.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

struct ImageObservation {
  static constexpr ObservationKind kKind = ObservationKind::kImage;
  static constexpr int kRows = 2;
  static constexpr bool kOffsetEntersAsMinusIdentity = false;

  /// The measurement, the target's distance, the image axes and A at the
  /// logged geometry (no term applied).
  static void Prepare(const CalibrationProblem& p, std::size_t i, const geo::EnuFrame& frame, ObservationExtras& extras);

  template <typename T>
  static void Error(const PreparedObservations& p, std::size_t i, const geo::SensorModelT<T>& model, T* error) {
    const TargetFrame& target = p.frames[p.target[i]];
    const ImagePoint& image = p.extras[i].image;
    const geo::ViewInEcef<T> view = geo::CorrectedViewInEcef(p.geometry[i], model);
    const geo::Vector3<T> from_view = target.reference_in_ecef_m.template cast<T>() - view.origin_m;
    const geo::Vector3<T> in_view = view.ecef_from_view.transpose() * from_view;
    error[0] = T(image.focal_length_px) * in_view.x() / in_view.z() - T(image.x_px);
    error[1] = T(image.focal_length_px) * in_view.y() / in_view.z() - T(image.y_px);
  }

  template <typename T, typename U>
  static void AddTarget(const PreparedObservations& p, std::size_t i, const U* offset_enu_m, T* error) {
    const Eigen::Matrix<double, 2, 3>& a = p.extras[i].image_target_jacobian;
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < 3; ++k) error[r] += T(a(r, k) * offset_enu_m[k]);
    }
  }

  static void TargetJacobian(const PreparedObservations& p, std::size_t i, double* a) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> out(a);
    out = p.extras[i].image_target_jacobian;
  }

  static Eigen::Matrix3d Covariance(const CalibrationProblem& p, std::size_t i, const geo::EnuFrame& frame,
                                    const geo::SensorVector& at, const SightingNoise& noise);
  /// de/d(measurements), the top 2 rows of a 3 x 9 (pixels per internal
  /// unit): the imaging axes' projection of the target's error at its
  /// distance, as Covariance propagates it (without the pixel noise).
  static geo::MeasurementsJacobian MeasurementJacobian(const CalibrationProblem& p, std::size_t i,
                                                       const geo::EnuFrame& frame, const geo::SensorVector& at);
};

}  // namespace eocal::calib
