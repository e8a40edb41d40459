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
// The five installation errors enter as exact rotations (their first-order
// forms are the paper's equations (11) and (12)):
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
// configured). "Before correction" means all five errors are zero.
//
// Everything here is a template over the scalar type T (double or a
// ceres::Jet) so that the estimators differentiate this very code. The WGS-84
// position of the platform is an input: it comes from GeographicLib
// (wgs84.h), which is not templated.
#pragma once

#include <cmath>

#include "eocal/geo/installation_errors.h"
#include "eocal/geo/rotation.h"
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

/// Rz(z) * Ry(y) * Rx(x), multiplied out (the product of three RotX/RotY/RotZ
/// costs four times the arithmetic, which matters for Jets):
///   [cz cy, cz sy sx - sz cx, cz sy cx + sz sx]
///   [sz cy, sz sy sx + cz cx, sz sy cx - cz sx]
///   [-sy,   cy sx,            cy cx           ]
template <typename T>
Matrix3<T> RotZYX(const T& z, const T& y, const T& x) {
  using std::cos;
  using std::sin;
  const T cz = cos(z), sz = sin(z), cy = cos(y), sy = sin(y), cx = cos(x), sx = sin(x);
  const T sy_sx = sy * sx, sy_cx = sy * cx;
  Matrix3<T> r;
  r << cz * cy, cz * sy_sx - sz * cx, cz * sy_cx + sz * sx,  //
      sz * cy, sz * sy_sx + cz * cx, sz * sy_cx - cz * sx,   //
      -sy, cy * sx, cy * cx;
  return r;
}

/// Rz(z) * Ry(y), multiplied out:
///   [cz cy, -sz, cz sy]
///   [sz cy,  cz, sz sy]
///   [-sy,    0,  cy   ]
template <typename T>
Matrix3<T> RotZY(const T& z, const T& y) {
  using std::cos;
  using std::sin;
  const T cz = cos(z), sz = sin(z), cy = cos(y), sy = sin(y);
  Matrix3<T> r;
  r << cz * cy, -sz, cz * sy,  //
      sz * cy, cz, sz * sy,    //
      -sy, T(0), cy;
  return r;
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

/// The installation errors as the two rotations they are.
template <typename T>
struct Misalignment {
  /// Rz(d_psi) * Ry(d_theta) * Rx(d_phi): multiplies ned_from_body on the left.
  Matrix3<T> pos = Matrix3<T>::Identity();
  /// Rz(d_beta) * Ry(d_alpha): multiplies body_from_view on the left.
  Matrix3<T> gimbal = Matrix3<T>::Identity();
};

/// The rotations of the five installation errors `errors_rad` (radians, five
/// values in Parameter order: pos_yaw, pos_pitch, pos_roll, gimbal_azimuth,
/// gimbal_pitch).
template <typename T>
Misalignment<T> MisalignmentFrom(const T* errors_rad) {
  Misalignment<T> m;
  m.pos = RotZYX(errors_rad[kPosYaw], errors_rad[kPosPitch], errors_rad[kPosRoll]);
  m.gimbal = RotZY(errors_rad[kGimbalAzimuth], errors_rad[kGimbalPitch]);
  return m;
}

/// The corrected ned_from_body' = misalignment.pos * ned_from_body.
template <typename T>
Matrix3<T> CorrectedNedFromBody(const SightingT<T>& s, const Misalignment<T>& misalignment) {
  return misalignment.pos * NedFromBody(s.roll_rad, s.pitch_rad, s.yaw_rad);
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
///   misalignment.pos * ned_from_body * (lever_arm + range * misalignment.gimbal * view_axis)
/// The geometry's scalar U may differ from the misalignment's T (double
/// measurements, Jet errors: what a Ceres residual needs); the result is T.
template <typename T, typename U>
Vector3<T> TargetOffsetInNed(const SightingGeometry<U>& g, const Misalignment<T>& misalignment,
                             const Vector3<U>& lever_arm_in_body_m) {
  const Vector3<T> view_axis_in_body = misalignment.gimbal * g.view_axis_in_body;
  const Vector3<T> offset_in_body = lever_arm_in_body_m + view_axis_in_body * g.range_m;
  return misalignment.pos * (g.ned_from_body * offset_in_body);
}

/// THE CHAIN: the target in ECEF (metres),
///   platform_in_ecef + ecef_from_ned * TargetOffsetInNed(...).
template <typename T, typename U>
Vector3<T> TargetInEcef(const SightingGeometry<U>& g, const Misalignment<T>& misalignment,
                        const Vector3<U>& lever_arm_in_body_m) {
  const Vector3<T> offset_in_ned = TargetOffsetInNed(g, misalignment, lever_arm_in_body_m);
  return g.ecef_from_ned * offset_in_ned + g.platform_in_ecef_m;
}

/// The target in ECEF (metres) of sighting `s`, whose POS reference point is
/// `platform_in_ecef_m` (from geo::EcefFromGeodetic).
template <typename T>
Vector3<T> TargetInEcef(const SightingT<T>& s, const Vector3<T>& platform_in_ecef_m,
                        const Misalignment<T>& misalignment,
                        const Vector3<T>& lever_arm_in_body_m) {
  return TargetInEcef(GeometryOf(s, platform_in_ecef_m), misalignment, lever_arm_in_body_m);
}

/// As above, with the five installation errors given as angles (radians, in
/// Parameter order).
template <typename T>
Vector3<T> TargetInEcef(const SightingT<T>& s, const Vector3<T>& platform_in_ecef_m,
                        const T* errors_rad, const Vector3<T>& lever_arm_in_body_m) {
  return TargetInEcef(s, platform_in_ecef_m, MisalignmentFrom(errors_rad), lever_arm_in_body_m);
}

}  // namespace eocal::geo
