// A laser-ranged sighting of a target: the first kind of observation.
//
//   e = E^T (target_in_ecef(terms) - reference_in_ecef) - offset_enu       (3 rows, metres)
//
// target_in_ecef(terms) is the one model (geo::TargetInEcef) with the sensor
// terms applied; E is the east-north-up axes at the target's reference
// position (columns, in ECEF), so E^T(...) is the geo-location error in
// metres east, north and up. offset_enu is the target's own block (its
// east-north-up offset from the reference, metres) when the bundle adjusts
// it, and zero for a fixed one: e is linear in it, de/d(offset) = -I. The
// residual is W e (residuals/observation_cost.h), W the square-root
// information of e's covariance, propagated from the input noise through
// the same model (residuals/noise_model.h: TargetCovarianceInEnu); |W e|^2
// is chi-square with 3 degrees of freedom when the noise model is right.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/residuals/observation_kind.h"
#include "eocal/calib/residuals/prepared_observations.h"
#include "eocal/geo/model.h"

namespace eocal::calib {

struct RangedSighting {
  static constexpr ObservationKind kKind = ObservationKind::kRangedSighting;
  static constexpr int kRows = 3;
  /// The offset enters as e - offset: the whitened target Jacobian is -W,
  /// exactly, without a product.
  static constexpr bool kOffsetEntersAsMinusIdentity = true;

  /// The error of observation `i` of `p` before the target's offset, under
  /// `model`: E^T (target_in_ecef - reference).
  template <typename T>
  static void Error(const PreparedObservations& p, std::size_t i, const geo::SensorModelT<T>& model, T* error) {
    const TargetFrame& target = p.frames[p.target[i]];
    const geo::Vector3<T> target_in_ecef = geo::TargetInEcef(p.geometry[i], model);
    // Subtract before rotating: the difference is small, the positions are
    // not. (Materialised: a lazy product would subtract again per row.)
    const geo::Vector3<T> error_in_ecef = target_in_ecef - target.reference_in_ecef_m;
    Eigen::Map<geo::Vector3<T>> out(error);
    out = target.enu_from_ecef * error_in_ecef;
  }

  /// The error with the target's offset (metres east, north, up): e - offset.
  template <typename T, typename U>
  static void AddTarget(const PreparedObservations&, std::size_t, const U* offset_enu_m, T* error) {
    for (int k = 0; k < 3; ++k) error[k] -= T(offset_enu_m[k]);
  }

  /// The covariance of e (m^2, east-north-up at the target `frame`): the
  /// input noise propagated through the model at the terms `at`.
  static Eigen::Matrix3d Covariance(const CalibrationProblem& p, std::size_t i, const geo::EnuFrame& frame,
                                    const geo::SensorVector& at, const SightingNoise& noise) {
    return TargetCovarianceInEnu(p.observations[i].sighting, frame, at, noise);
  }

  /// de/d(measurements): the 3 x 9 derivative of e with respect to the
  /// noisy quantities (internal units) at the terms `at`, so that
  /// Covariance = E diag(sigma^2) E^T: what an error correlated in time
  /// does to e (residuals/correlated_errors.h).
  static geo::MeasurementsJacobian MeasurementJacobian(const CalibrationProblem& p, std::size_t i,
                                                       const geo::EnuFrame& frame, const geo::SensorVector& at) {
    return TargetJacobianInEnu(p.observations[i].sighting, frame, at);
  }

  /// de/d(offset), row-major 3 x 3: -I.
  static void TargetJacobian(const PreparedObservations&, std::size_t, double* a) {
    for (int k = 0; k < 9; ++k) a[k] = k % 4 == 0 ? -1.0 : 0.0;
  }
};

}  // namespace eocal::calib
