// A sighting without a laser range (the laser off, or a range that was
// computed rather than measured): the second kind of observation.
//
//   e = B^T (E^T (point_in_ecef(terms) - reference_in_ecef) - offset_enu)     (2 rows, metres)
//
// point_in_ecef(terms) is where the corrected line of sight (the one model,
// geo::TargetOffsetInNedAtDistance, every term but the laser's applied) is
// at the target's distance d from the platform; B holds two unit vectors
// across the line of sight from the platform to the target's reference, so
// e is how far the line of sight misses the target, across it, in metres at
// the target. B and d are fixed when the observations are prepared: the
// along-line part they drop is second order in the line of sight's error
// (d eps^2 / 2, millimetres at 5 km and 1 mrad), so the residual is
// e linear in the target's offset, de/d(offset) = -B^T, and the laser's
// terms have no effect on it (an angle-only flight determines none of
// them). Its covariance is the input noise (all but the range) propagated
// through the same chain, B^T S B.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>

#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/residuals/observation_kind.h"
#include "eocal/calib/residuals/prepared_observations.h"
#include "eocal/geo/model.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

/// Two unit vectors across the line from `platform_in_ecef_m` to the origin
/// of `frame` (east-north-up at it; the first horizontal, the second up
/// the other side), and the distance (m).
void AcrossTheLineOfSight(const Eigen::Vector3d& platform_in_ecef_m, const geo::EnuFrame& frame,
                          Eigen::Matrix<double, 3, 2>& across_enu, double& distance_m);

/// The input noise of every quantity but the range propagated to the point
/// at `distance_m` along the line of sight (m^2, east-north-up at `frame`),
/// at the terms `at` without the laser's.
/// The 3 x 9 derivative of the target's east-north-up position with
/// respect to the noisy quantities for the sighting `s` at `distance_m`
/// instead of its range, without the laser (its terms and its range's
/// column zero): what a sighting without a range is compared with.
geo::MeasurementsJacobian JacobianAtDistance(const geo::Sighting& s, double distance_m, const geo::EnuFrame& frame,
                                             const geo::SensorVector& at);

Eigen::Matrix3d CovarianceAtDistance(const geo::Sighting& s, double distance_m, const geo::EnuFrame& frame,
                                     const geo::SensorVector& at, const SightingNoise& noise);

struct AngleOnlySighting {
  static constexpr ObservationKind kKind = ObservationKind::kAngleOnly;
  static constexpr int kRows = 2;
  static constexpr bool kOffsetEntersAsMinusIdentity = false;

  /// B and d, from the sighting's platform and its target's reference.
  static void Prepare(const CalibrationProblem& p, std::size_t i, const geo::EnuFrame& frame, ObservationExtras& extras) {
    const geo::Sighting& s = p.observations[i].sighting;
    const Eigen::Vector3d platform = geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
    AcrossTheLineOfSight(platform, frame, extras.across_enu, extras.distance_m);
  }

  template <typename T>
  static void Error(const PreparedObservations& p, std::size_t i, const geo::SensorModelT<T>& model, T* error) {
    const TargetFrame& target = p.frames[p.target[i]];
    const ObservationExtras& extras = p.extras[i];
    const geo::SightingGeometry<double>& g = p.geometry[i];
    const geo::Vector3<T> offset_in_ned = geo::TargetOffsetInNedAtDistance(g, model, T(extras.distance_m));
    const geo::Vector3<T> point_in_ecef = g.ecef_from_ned * offset_in_ned + g.platform_in_ecef_m;
    const geo::Vector3<T> error_in_ecef = point_in_ecef - target.reference_in_ecef_m;
    const geo::Vector3<T> error_in_enu = target.enu_from_ecef * error_in_ecef;
    Eigen::Map<Eigen::Matrix<T, 2, 1>> out(error);
    out = extras.across_enu.transpose() * error_in_enu;
  }

  template <typename T, typename U>
  static void AddTarget(const PreparedObservations& p, std::size_t i, const U* offset_enu_m, T* error) {
    const Eigen::Matrix<double, 3, 2>& b = p.extras[i].across_enu;
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < 3; ++k) error[r] -= T(b(k, r) * offset_enu_m[k]);
    }
  }

  /// de/d(offset), row-major 2 x 3: -B^T.
  static void TargetJacobian(const PreparedObservations& p, std::size_t i, double* a) {
    const Eigen::Matrix<double, 3, 2>& b = p.extras[i].across_enu;
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < 3; ++k) a[r * 3 + k] = -b(k, r);
    }
  }

  /// de/d(measurements), the top 2 rows of a 3 x 9: B^T J at the target's
  /// distance (JacobianAtDistance).
  static geo::MeasurementsJacobian MeasurementJacobian(const CalibrationProblem& p, std::size_t i,
                                                       const geo::EnuFrame& frame, const geo::SensorVector& at) {
    ObservationExtras extras;
    Prepare(p, i, frame, extras);
    geo::MeasurementsJacobian e = geo::MeasurementsJacobian::Zero();
    e.topRows<2>() = extras.across_enu.transpose() *
                     JacobianAtDistance(p.observations[i].sighting, extras.distance_m, frame, at);
    return e;
  }

  /// B^T S B in the top-left 2 x 2, S the noise at the target's distance.
  static Eigen::Matrix3d Covariance(const CalibrationProblem& p, std::size_t i, const geo::EnuFrame& frame,
                                    const geo::SensorVector& at, const SightingNoise& noise) {
    ObservationExtras extras;
    Prepare(p, i, frame, extras);
    const Eigen::Matrix3d s = CovarianceAtDistance(p.observations[i].sighting, extras.distance_m, frame, at, noise);
    Eigen::Matrix3d out = Eigen::Matrix3d::Zero();
    out.topLeftCorner<2, 2>() = extras.across_enu.transpose() * s * extras.across_enu;
    return out;
  }
};

}  // namespace eocal::calib
