// The target's Jacobians, by Jets through the one model (model.h), in two
// passes: with respect to the sighting's nine measurements (the noise
// propagation of noise_model.cc, which the estimator whitens with, and of
// target_uncertainty.cc), and with respect to a calibration's terms
// (target_uncertainty.cc). Derivatives in SightingT order: latitude,
// longitude, height, roll, pitch, yaw, gimbal azimuth, gimbal pitch, range.
//
// What makes them cheap enough for `geolocate --uncertainty` (a Jet's cost
// grows with its number of derivatives, and the rotations' trigonometry and
// products are most of the arithmetic):
//  - the chain ends target = platform + ecef_from_ned(B, L) * offset_in_ned
//    (model.h's TargetInEcef), and the offset does not depend on the
//    platform's latitude, longitude or height. So the Jets of the
//    measurements carry only the six the offset depends on, through
//    model.h's TargetOffsetInNed; the platform's three derivatives come from
//    the radii of curvature and from ecef_from_ned's derivative applied to
//    the offset;
//  - the geometry (model.h's SightingGeometry) is built from the model's
//    own functions in small Jets, each carrying only the measurements it
//    depends on (three for the attitude, two for the line of sight), then
//    widened;
//  - the terms' Jacobian runs the chain with the geometry in doubles and
//    only the terms as Jets;
//  - the model (SensorModelT of Jets) is built once per calibration by the
//    caller: its rotations do not depend on the sighting.
#pragma once

#include <ceres/jet.h>

#include <GeographicLib/Ellipsoid.hpp>
#include <cmath>

#include "eocal/geo/model.h"
#include "eocal/geo/sighting_noise.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

// The Jacobians' entry points are flattened (EOCAL_FLATTEN_JET_CHAIN):
// GCC otherwise leaves Eigen's small loops over a Jet's derivatives as
// calls, which cost more than the arithmetic. Not under a sanitizer, where
// speed does not matter and GCC took over 30 minutes and 3.7 GB on
// target_uncertainty.cc's flattened, instrumented chain (63 s without).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define EOCAL_FLATTEN_JET_CHAIN
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define EOCAL_FLATTEN_JET_CHAIN
#endif
#endif
#ifndef EOCAL_FLATTEN_JET_CHAIN
#define EOCAL_FLATTEN_JET_CHAIN [[gnu::flatten]]
#endif

namespace eocal::calib::internal {

/// The Jets of the measurements: the six the offset in NED depends on.
inline constexpr int kOffsetMeasurements = 6;  // roll, pitch, yaw, gimbal azimuth and pitch, range
static_assert(geo::kNumNoisy == 3 + kOffsetMeasurements && geo::IndexOf(geo::Quantity::kRoll) == 3 &&
                  geo::IndexOf(geo::Quantity::kRange) == 8,
              "MeasurementsJacobianInEcef knows the platform's position as the first three noisy quantities "
              "and the six the offset depends on as the next six");
using MeasurementJet = ceres::Jet<double, kOffsetMeasurements>;

/// `x` as a Jet of N derivatives: its M derivatives in slots first..first+M-1.
template <int N, int M>
ceres::Jet<double, N> Widened(const ceres::Jet<double, M>& x, int first) {
  ceres::Jet<double, N> y(x.a);
  y.v.template segment<M>(first) = x.v;
  return y;
}

template <int N, int M, int R, int C>
Eigen::Matrix<ceres::Jet<double, N>, R, C> Widened(
    const Eigen::Matrix<ceres::Jet<double, M>, R, C>& x, int first) {
  Eigen::Matrix<ceres::Jet<double, N>, R, C> y;
  for (int i = 0; i < R * C; ++i) y(i) = Widened<N>(x(i), first);
  return y;
}

/// The model of `values` (only `active` applied) in measurement Jets: a
/// constant, built once per calibration.
inline geo::SensorModelT<MeasurementJet> MeasurementJetModel(const geo::SensorVector& values,
                                                             const geo::TermSet& active) {
  return geo::SensorModelT<MeasurementJet>(values.cast<MeasurementJet>().eval(), active);
}

/// What a sighting's measurements fix before any term applies (model.h's
/// SightingGeometry), computed once for both passes: the rotations in small
/// Jets of the measurements each depends on.
struct GeometryPieces {
  geo::Matrix3<ceres::Jet<double, 2>> ecef_from_ned;      ///< derivatives: latitude, longitude
  geo::Matrix3<ceres::Jet<double, 3>> ned_from_body;      ///< roll, pitch, yaw
  geo::Vector3<ceres::Jet<double, 2>> view_axis_in_body;  ///< gimbal azimuth, pitch
  Eigen::Vector3d platform_in_ecef_m;

  explicit GeometryPieces(const geo::Sighting& s)
      : ecef_from_ned(geo::EcefFromNed(ceres::Jet<double, 2>(s.lat_rad, 0),
                                       ceres::Jet<double, 2>(s.lon_rad, 1))),
        ned_from_body(geo::NedFromBody(ceres::Jet<double, 3>(s.roll_rad, 0),
                                       ceres::Jet<double, 3>(s.pitch_rad, 1),
                                       ceres::Jet<double, 3>(s.yaw_rad, 2))),
        view_axis_in_body(geo::ViewAxisInBody(ceres::Jet<double, 2>(s.gimbal_azimuth_rad, 0),
                                              ceres::Jet<double, 2>(s.gimbal_pitch_rad, 1))),
        platform_in_ecef_m(geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m})) {}

  /// The geometry in doubles: GeometryOf(s, platform), from the Jets' values.
  geo::SightingGeometry<double> Values(const geo::Sighting& s) const {
    geo::SightingGeometry<double> g;
    g.platform_in_ecef_m = platform_in_ecef_m;
    for (int i = 0; i < 9; ++i) {
      g.ecef_from_ned(i) = ecef_from_ned(i).a;
      g.ned_from_body(i) = ned_from_body(i).a;
    }
    for (int i = 0; i < 3; ++i) g.view_axis_in_body[i] = view_axis_in_body[i].a;
    g.measured = s;
    return g;
  }
};

/// The 3 x 9 Jacobian (m per internal unit) of the target of `s` in ECEF
/// with respect to its nine measurements, under `model`
/// (MeasurementJetModel); `pieces` are GeometryPieces(s).
inline geo::MeasurementsJacobian MeasurementsJacobianInEcef(
    const geo::Sighting& s, const GeometryPieces& pieces,
    const geo::SensorModelT<MeasurementJet>& model) {
  using Jet = MeasurementJet;
  // The geometry with derivatives 0-2: roll, pitch, yaw; 3-4: gimbal
  // azimuth and pitch; 5: range.
  geo::SightingGeometry<Jet> g;
  g.measured = s.Cast<Jet>();
  g.measured.roll_rad.v[0] = 1;
  g.measured.pitch_rad.v[1] = 1;
  g.measured.yaw_rad.v[2] = 1;
  g.measured.gimbal_azimuth_rad.v[3] = 1;
  g.measured.gimbal_pitch_rad.v[4] = 1;
  g.measured.range_m.v[5] = 1;
  g.ned_from_body = Widened<kOffsetMeasurements>(pieces.ned_from_body, 0);
  g.view_axis_in_body = Widened<kOffsetMeasurements>(pieces.view_axis_in_body, 3);
  Eigen::Matrix3d ecef_from_ned;
  for (int i = 0; i < 9; ++i) ecef_from_ned(i) = pieces.ecef_from_ned(i).a;
  g.ecef_from_ned = ecef_from_ned.cast<Jet>();
  g.platform_in_ecef_m = pieces.platform_in_ecef_m.cast<Jet>();

  const geo::Vector3<Jet> offset = geo::TargetOffsetInNed(g, model);
  Eigen::Vector3d offset_value;
  Eigen::Matrix<double, 3, kOffsetMeasurements> offset_jacobian;
  for (int k = 0; k < 3; ++k) {
    offset_value[k] = offset[k].a;
    offset_jacobian.row(k) = offset[k].v.transpose();
  }

  // target = platform + ecef_from_ned * offset. The platform moves along
  // the local north, east and up axes (ecef_from_ned's columns, up = -down)
  // by the meridional radius of curvature M = a (1 - e^2) / W^3 and the
  // transverse one N = a / W, W = sqrt(1 - e^2 sin^2 B), at its height
  // (GeographicLib's WGS-84 constants; sin B and cos B are ecef_from_ned's
  // -(2,2) and (2,0)); ecef_from_ned turns with latitude and longitude.
  const GeographicLib::Ellipsoid& wgs84 = GeographicLib::Ellipsoid::WGS84();
  const double a = wgs84.EquatorialRadius(), e2 = wgs84.EccentricitySq();
  const double sin_lat = -ecef_from_ned(2, 2), cos_lat = ecef_from_ned(2, 0);
  const double w = std::sqrt(1 - e2 * sin_lat * sin_lat);
  const double meridional_m = a * (1 - e2) / (w * w * w) + s.height_m;
  const double transverse_m = (a / w + s.height_m) * cos_lat;
  geo::MeasurementsJacobian j;
  for (int k = 0; k < 3; ++k) {
    double turn_lat = 0, turn_lon = 0;
    for (int m = 0; m < 3; ++m) {
      turn_lat += pieces.ecef_from_ned(k, m).v[0] * offset_value[m];
      turn_lon += pieces.ecef_from_ned(k, m).v[1] * offset_value[m];
    }
    j(k, 0) = meridional_m * ecef_from_ned(k, 0) + turn_lat;
    j(k, 1) = transverse_m * ecef_from_ned(k, 1) + turn_lon;
    j(k, 2) = -ecef_from_ned(k, 2);
  }
  j.rightCols<kOffsetMeasurements>() = ecef_from_ned * offset_jacobian;
  return j;
}

/// The 3 x N Jacobian (m per internal unit) of the target in ECEF, of
/// geometry `g` (GeometryPieces::Values), with respect to what `model`'s N
/// derivatives are seeded with (the estimated terms), the measurements held.
template <int N>
Eigen::Matrix<double, 3, N> TermsJacobianInEcef(
    const geo::SightingGeometry<double>& g, const geo::SensorModelT<ceres::Jet<double, N>>& model) {
  const geo::Vector3<ceres::Jet<double, N>> target = geo::TargetInEcef(g, model);
  Eigen::Matrix<double, 3, N> j;
  for (int k = 0; k < 3; ++k) j.row(k) = target[k].v.transpose();
  return j;
}

}  // namespace eocal::calib::internal
