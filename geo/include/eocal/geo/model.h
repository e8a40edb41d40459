// The geo-location model: the one implementation of the rotation chain.
//
// Frames (the paper's section 2.2):
//   V  imaging: line of sight along +Zv
//   B  aircraft body (ARINC): X nose, Y right wing, Z down
//   P  navigation: north-east-down (NED) at the platform
//   G  Earth-centred Earth-fixed (ECEF), WGS-84
//
// Rotations, named target_from_source:
//   body_from_view = Rz(beta) * Ry(alpha)                    paper eq. (3)
//   ned_from_body  = Rz(psi) * Ry(theta) * Rx(phi)           paper eq. (4)
//   ecef_from_ned  = Rz(L) * Ry(-B - pi/2)                   paper eq. (5)
//
// The terms of the sensor model (sensor_model.h; docs/geometry.md, the terms)
// enter exactly; the five installation angles as rotations (their
// first-order forms are the paper's equations (11) and (12)):
//
//   rho'           = rho * (1 + s) + b
//   attitude'      = attitude + attitude_rate * dt            (phi, theta, psi)
//   ned_from_body' = Rz(d_psi) Ry(d_theta) Rx(d_phi) * Rz(psi') Ry(theta') Rx(phi')
//   body_from_view'= Rz(d_beta) Ry(d_alpha) * Rz(beta) Rx(t) Ry(alpha + i)
//   u_v            = Rx(c) [0, 0, 1]^T
//   target_in_ecef = platform_in_ecef
//                  + ecef_from_ned * (v_ned * dt + ned_from_body' * (l + body_from_view' * u_v * rho'))
//
// (paper eqs. (6)-(8) and (13) when every term but the five angles is
// zero), where platform_in_ecef is the POS reference point as logged, l the
// body-frame lever arm from it to the gimbal's centre of rotation (it turns
// with the corrected body attitude: it is fixed to the airframe), and
// ecef_from_ned is taken at the logged latitude and longitude. "Before
// correction" means every term is zero.
//
// Everything here is a template over the scalar type T (double or a
// ceres::Jet) so that the estimators differentiate this very code. The WGS-84
// position of the platform is an input: it comes from GeographicLib
// (wgs84.h), which is not templated.
#pragma once

#include <cmath>

#include "eocal/geo/rotation.h"
#include "eocal/geo/sensor_model.h"
#include "eocal/geo/sighting.h"

namespace eocal::geo {

/// The line of sight (+Zv) in the body frame: body_from_view * [0 0 1]^T =
/// [cos(beta) sin(alpha), sin(beta) sin(alpha), cos(alpha)]^T, a unit vector.
template <typename T>
Vector3<T> ViewAxisInBody(const T& azimuth_rad, const T& pitch_rad) {
  using std::cos;
  using std::sin;
  const T sin_pitch = sin(pitch_rad);
  return {cos(azimuth_rad) * sin_pitch, sin(azimuth_rad) * sin_pitch, cos(pitch_rad)};
}

/// The line of sight in the body frame of a gimbal whose pitch axis is tilted
/// by `tilt_rad` from perpendicular to the azimuth axis and whose line of
/// sight is `collimation_rad` off perpendicular to the pitch axis:
///   Rz(beta) * Rx(t) * Ry(a) * Rx(c) * [0, 0, 1]^T,   a = alpha + i,
/// multiplied out: with w = Ry(a) Rx(c) e_z = [sin a cos c, -sin c, cos a cos c],
///   v = Rx(t) w = [w1, cos t w2 - sin t w3, sin t w2 + cos t w3],
///   result = [cos beta v1 - sin beta v2, sin beta v1 + cos beta v2, v3].
/// With t = c = 0 it is ViewAxisInBody(beta, a).
template <typename T>
Vector3<T> LineOfSightInBody(const T& azimuth_rad, const T& pitch_rad, const T& tilt_rad,
                             const T& collimation_rad) {
  using std::cos;
  using std::sin;
  const T sa = sin(pitch_rad), ca = cos(pitch_rad), sc = sin(collimation_rad), cc = cos(collimation_rad);
  const T st = sin(tilt_rad), ct = cos(tilt_rad), sb = sin(azimuth_rad), cb = cos(azimuth_rad);
  const T w1 = sa * cc, w2 = -sc, w3 = ca * cc;
  const T v2 = ct * w2 - st * w3, v3 = st * w2 + ct * w3;
  return {cb * w1 - sb * v2, sb * w1 + cb * v2, v3};
}

/// body_from_view = Rz(beta) * Ry(alpha): the gimbal's encoder angles
/// (azimuth beta, pitch alpha, radians), paper eq. (3).
template <typename T>
Matrix3<T> BodyFromView(const T& azimuth_rad, const T& pitch_rad) {
  return RotZY(azimuth_rad, pitch_rad);
}

/// ned_from_body = Rz(yaw) * Ry(pitch) * Rx(roll): the POS attitude (radians),
/// paper eq. (4).
template <typename T>
Matrix3<T> NedFromBody(const T& roll_rad, const T& pitch_rad, const T& yaw_rad) {
  return RotZYX(yaw_rad, pitch_rad, roll_rad);
}

/// ecef_from_ned = Rz(L) * Ry(-B - pi/2) at geodetic latitude B and longitude
/// L (radians), paper eq. (5), written out:
///   [-sin B cos L, -sin L, -cos B cos L]
///   [-sin B sin L,  cos L, -cos B sin L]
///   [ cos B,        0,     -sin B      ]
template <typename T>
Matrix3<T> EcefFromNed(const T& lat_rad, const T& lon_rad) {
  using std::cos;
  using std::sin;
  const T sb = sin(lat_rad), cb = cos(lat_rad);
  const T sl = sin(lon_rad), cl = cos(lon_rad);
  Matrix3<T> r;
  r << -sb * cl, -sl, -cb * cl,  //
      -sb * sl, cl, -cb * sl,    //
      cb, T(0), -sb;
  return r;
}

/// ned_from_body of the POS state the sighting's latency points at:
/// Rz(psi') Ry(theta') Rx(phi') with each angle moved by its rate times dt.
template <typename T, typename U>
Matrix3<T> NedFromBodyAfterLatency(const SightingT<U>& s, const T& time_offset_s) {
  return NedFromBody(T(s.roll_rad) + T(s.roll_rate_rps) * time_offset_s,
                     T(s.pitch_rad) + T(s.pitch_rate_rps) * time_offset_s,
                     T(s.yaw_rad) + T(s.yaw_rate_rps) * time_offset_s);
}

/// The corrected ned_from_body' = pos_misalignment * ned_from_body of the
/// state the latency points at.
template <typename T>
Matrix3<T> CorrectedNedFromBody(const SightingT<T>& s, const SensorModelT<T>& model) {
  if (model.latency) return model.pos_misalignment * NedFromBodyAfterLatency(s, model.time_offset);
  return model.pos_misalignment * NedFromBody(s.roll_rad, s.pitch_rad, s.yaw_rad);
}

/// What a sighting's measurements fix before any term of the sensor model
/// is applied: the platform, its NED axes, the POS attitude, the line of
/// sight in the body frame as the encoders report it, and the measurements
/// themselves (for the terms that move them). Computing it once per
/// sighting lets an estimator vary only the terms (see TargetInEcef below).
template <typename T>
struct SightingGeometry {
  Vector3<T> platform_in_ecef_m;  ///< POS reference point, as logged
  Matrix3<T> ecef_from_ned;       ///< eq. (5) at the platform
  Matrix3<T> ned_from_body;       ///< eq. (4), as the POS reports it
  Vector3<T> view_axis_in_body;   ///< eq. (3)'s third column, as the encoders report it
  SightingT<T> measured;          ///< encoders, attitude, rates and velocity, range
};

/// The geometry of sighting `s`, whose POS reference point is
/// `platform_in_ecef_m` (from geo::EcefFromGeodetic).
template <typename T>
SightingGeometry<T> GeometryOf(const SightingT<T>& s, const Vector3<T>& platform_in_ecef_m) {
  return {platform_in_ecef_m, EcefFromNed(s.lat_rad, s.lon_rad),
          NedFromBody(s.roll_rad, s.pitch_rad, s.yaw_rad),
          ViewAxisInBody(s.gimbal_azimuth_rad, s.gimbal_pitch_rad), s};
}

/// The line of sight in the body frame with the gimbal's terms applied:
/// gimbal_misalignment * Rz(beta) Rx(t) Ry(alpha + i) Rx(c) e_z.
template <typename T, typename U>
Vector3<T> CorrectedLineOfSightInBody(const SightingGeometry<U>& g, const SensorModelT<T>& model) {
  if (!model.encoder_terms) return model.gimbal_misalignment * g.view_axis_in_body;
  const T azimuth(g.measured.gimbal_azimuth_rad);
  const T pitch = T(g.measured.gimbal_pitch_rad) + model.pitch_index;
  if (!model.axis_errors) return model.gimbal_misalignment * ViewAxisInBody(azimuth, pitch);
  return model.gimbal_misalignment *
         LineOfSightInBody(azimuth, pitch, model.axis_tilt, model.collimation);
}

/// The vector from the POS reference point as logged to the target in NED
/// (metres):
///   v_ned * dt + ned_from_body' * (lever_arm + rho' * line_of_sight')
/// The geometry's scalar U may differ from the model's T (double
/// measurements, Jet terms: what a Ceres residual needs); the result is T.
template <typename T, typename U>
Vector3<T> TargetOffsetInNedAtDistance(const SightingGeometry<U>& g, const SensorModelT<T>& model, const T& range);

template <typename T, typename U>
Vector3<T> TargetOffsetInNed(const SightingGeometry<U>& g, const SensorModelT<T>& model) {
  return TargetOffsetInNedAtDistance(g, model, T(g.measured.range_m * model.range_scale_factor + model.range_bias));
}

/// As TargetOffsetInNed, with the point `range` metres along the corrected
/// line of sight from the gimbal's centre instead of at the laser's range
/// (whose terms are then not applied): where a sighting without a range
/// puts a target at a known distance.
template <typename T, typename U>
Vector3<T> TargetOffsetInNedAtDistance(const SightingGeometry<U>& g, const SensorModelT<T>& model, const T& range) {
  const Vector3<T> line_of_sight = CorrectedLineOfSightInBody(g, model);
  const Vector3<T> offset_in_body = model.lever_arm_in_body_m + line_of_sight * range;
  if (!model.latency) return model.pos_misalignment * (g.ned_from_body * offset_in_body);
  const SightingT<U>& s = g.measured;
  const Vector3<T> platform_moved(T(s.vel_north_mps) * model.time_offset,
                                  T(s.vel_east_mps) * model.time_offset,
                                  T(s.vel_down_mps) * model.time_offset);
  const Matrix3<T> ned_from_body = NedFromBodyAfterLatency(s, model.time_offset);
  return platform_moved + model.pos_misalignment * (ned_from_body * offset_in_body);
}

/// The imaging frame V of the sighting with the terms applied, in ECEF:
/// its origin (the gimbal's centre, platform + ecef_from_ned (v_ned dt +
/// ned_from_body' l)) and its axes ecef_from_view = ecef_from_ned *
/// ned_from_body' * body_from_view', with
///   body_from_view' = gimbal_misalignment * Rz(beta) Rx(t) Ry(alpha + i) Rx(c),
/// whose third column is the corrected line of sight
/// (CorrectedLineOfSightInBody): TargetInEcef is origin + ecef_from_view *
/// [0, 0, rho']. An image's x and y axes are V's X and Y.
template <typename T>
struct ViewInEcef {
  Vector3<T> origin_m;
  Matrix3<T> ecef_from_view;
};
template <typename T, typename U>
ViewInEcef<T> CorrectedViewInEcef(const SightingGeometry<U>& g, const SensorModelT<T>& model) {
  const SightingT<U>& s = g.measured;
  const T pitch = T(s.gimbal_pitch_rad) + model.pitch_index;
  const Matrix3<T> body_from_view = model.gimbal_misalignment * RotZ(T(s.gimbal_azimuth_rad)) *
                                    RotX(model.axis_tilt) * RotY(pitch) * RotX(model.collimation);
  Matrix3<T> ned_from_body = model.pos_misalignment * g.ned_from_body.template cast<T>();
  Vector3<T> moved = Vector3<T>::Zero();
  if (model.latency) {
    ned_from_body = model.pos_misalignment * NedFromBodyAfterLatency(s, model.time_offset);
    moved = Vector3<T>(T(s.vel_north_mps), T(s.vel_east_mps), T(s.vel_down_mps)) * model.time_offset;
  }
  const Matrix3<T> ecef_from_ned = g.ecef_from_ned.template cast<T>();
  ViewInEcef<T> view;
  view.origin_m = g.platform_in_ecef_m.template cast<T>() + ecef_from_ned * (moved + ned_from_body * model.lever_arm_in_body_m);
  view.ecef_from_view = ecef_from_ned * ned_from_body * body_from_view;
  return view;
}

/// THE CHAIN: the target in ECEF (metres),
///   platform_in_ecef + ecef_from_ned * TargetOffsetInNed(...).
template <typename T, typename U>
Vector3<T> TargetInEcef(const SightingGeometry<U>& g, const SensorModelT<T>& model) {
  const Vector3<T> offset_in_ned = TargetOffsetInNed(g, model);
  return g.ecef_from_ned * offset_in_ned + g.platform_in_ecef_m;
}

/// The target in ECEF (metres) of sighting `s`, whose POS reference point is
/// `platform_in_ecef_m` (from geo::EcefFromGeodetic).
template <typename T>
Vector3<T> TargetInEcef(const SightingT<T>& s, const Vector3<T>& platform_in_ecef_m,
                        const SensorModelT<T>& model) {
  return TargetInEcef(GeometryOf(s, platform_in_ecef_m), model);
}

}  // namespace eocal::geo
