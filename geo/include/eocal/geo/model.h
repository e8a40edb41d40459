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
// The terms of the sensor model (sensor_model.h) enter as exact rotations
// (the five installation errors' first-order forms are the paper's
// equations (11) and (12)):
//   ned_from_body' = Rz(d_psi) * Ry(d_theta) * Rx(d_phi) * ned_from_body
//   body_from_view' = Rz(d_beta) * Ry(d_alpha) * body_from_view
//
// and the target is (paper eqs. (6)-(8), (13), with an optional lever arm)
//   target_in_ecef = platform_in_ecef
//                  + ecef_from_ned * ned_from_body' * (lever_arm_in_body
//                                     + body_from_view' * [0, 0, range]^T)
//
// where platform_in_ecef is the POS reference point and lever_arm_in_body the
// body-frame offset from it to the gimbal's centre of rotation (zero unless
// configured). "Before correction" means every term is zero.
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

/// The corrected ned_from_body' = model.pos_misalignment * ned_from_body.
template <typename T>
Matrix3<T> CorrectedNedFromBody(const SightingT<T>& s, const SensorModelT<T>& model) {
  return model.pos_misalignment * NedFromBody(s.roll_rad, s.pitch_rad, s.yaw_rad);
}

/// What a sighting's measurements fix before any installation error is
/// applied: the platform, its NED axes, the POS attitude, the line of sight
/// in the body frame and the range. Computing it once per sighting lets an
/// estimator vary only the misalignment (see TargetInEcef below).
template <typename T>
struct SightingGeometry {
  Vector3<T> platform_in_ecef_m;  ///< POS reference point
  Matrix3<T> ecef_from_ned;       ///< eq. (5) at the platform
  Matrix3<T> ned_from_body;       ///< eq. (4), as the POS reports it
  Vector3<T> view_axis_in_body;   ///< eq. (3)'s third column, as the encoders report it
  T range_m;
};

/// The geometry of sighting `s`, whose POS reference point is
/// `platform_in_ecef_m` (from geo::EcefFromGeodetic).
template <typename T>
SightingGeometry<T> GeometryOf(const SightingT<T>& s, const Vector3<T>& platform_in_ecef_m) {
  return {platform_in_ecef_m, EcefFromNed(s.lat_rad, s.lon_rad),
          NedFromBody(s.roll_rad, s.pitch_rad, s.yaw_rad),
          ViewAxisInBody(s.gimbal_azimuth_rad, s.gimbal_pitch_rad), s.range_m};
}

/// The vector from the POS reference point to the target in NED (metres):
///   pos_misalignment * ned_from_body * (lever_arm + range * gimbal_misalignment * view_axis)
/// The geometry's scalar U may differ from the model's T (double
/// measurements, Jet terms: what a Ceres residual needs); the result is T.
template <typename T, typename U>
Vector3<T> TargetOffsetInNed(const SightingGeometry<U>& g, const SensorModelT<T>& model,
                             const Vector3<U>& lever_arm_in_body_m) {
  const Vector3<T> view_axis_in_body = model.gimbal_misalignment * g.view_axis_in_body;
  const Vector3<T> offset_in_body = lever_arm_in_body_m + view_axis_in_body * g.range_m;
  return model.pos_misalignment * (g.ned_from_body * offset_in_body);
}

/// THE CHAIN: the target in ECEF (metres),
///   platform_in_ecef + ecef_from_ned * TargetOffsetInNed(...).
template <typename T, typename U>
Vector3<T> TargetInEcef(const SightingGeometry<U>& g, const SensorModelT<T>& model,
                        const Vector3<U>& lever_arm_in_body_m) {
  const Vector3<T> offset_in_ned = TargetOffsetInNed(g, model, lever_arm_in_body_m);
  return g.ecef_from_ned * offset_in_ned + g.platform_in_ecef_m;
}

/// The target in ECEF (metres) of sighting `s`, whose POS reference point is
/// `platform_in_ecef_m` (from geo::EcefFromGeodetic).
template <typename T>
Vector3<T> TargetInEcef(const SightingT<T>& s, const Vector3<T>& platform_in_ecef_m,
                        const SensorModelT<T>& model, const Vector3<T>& lever_arm_in_body_m) {
  return TargetInEcef(GeometryOf(s, platform_in_ecef_m), model, lever_arm_in_body_m);
}

}  // namespace eocal::geo
