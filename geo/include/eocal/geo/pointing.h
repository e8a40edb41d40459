// The model run backwards: where the gimbal must point, and what the laser
// reads, for a platform to sight a known target. Simulation uses it to make
// the encoder angles and ranges that a platform with the given sensor terms
// would report.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "eocal/geo/model.h"

namespace eocal::geo {

/// What the gimbal encoders and the rangefinder read when the line of sight
/// is on a target.
template <typename T>
struct GimbalReading {
  T gimbal_azimuth_rad{0};  ///< beta in (-pi, pi]
  T gimbal_pitch_rad{0};    ///< alpha, with alpha + i in [0, pi]
  T range_m{0};             ///< what the laser reports (m): the distance, less the bias, over 1 + s
};

/// Inverts TargetInEcef for the gimbal angles and the range. `pose` gives the
/// platform position and attitude as logged, with its velocity and rates
/// when the model has a latency (its gimbal and range fields are ignored);
/// `platform_in_ecef_m` is its position from EcefFromGeodetic. With
///   d = ned_from_body'^T * (ecef_from_ned^T * (target - platform) - v_ned dt) - lever_arm
/// the distance is |d|, the reported range (|d| - b) / (1 + s), and
///   u = gimbal_misalignment^T * d / |d| = Rz(beta) Rx(t) Ry(a) Rx(c) e_z,  a = alpha + i,
/// the unit line of sight in the gimbal's base frame. Its z component does
/// not depend on beta: u_z = -sin t sin c + cos t cos c cos a, so
/// a = arccos((u_z + sin t sin c) / (cos t cos c)) in [0, pi]; then with v =
/// Rx(t) Ry(a) Rx(c) e_z, beta = atan2(u_y, u_x) - atan2(v_y, v_x). With
/// t = c = 0 this is beta = atan2(u_y, u_x), a = arccos(u_z); straight down
/// (u_x = u_y = 0) gives beta = 0. Feeding the reading back through
/// TargetInEcef returns the target.
template <typename T>
GimbalReading<T> PointAt(const SightingT<T>& pose, const Vector3<T>& platform_in_ecef_m,
                         const Vector3<T>& target_in_ecef_m, const SensorModelT<T>& model) {
  using std::acos;
  using std::atan2;
  using std::cos;
  using std::sin;
  const Matrix3<T> ned_from_ecef = EcefFromNed(pose.lat_rad, pose.lon_rad).transpose();
  const Matrix3<T> body_from_ned = CorrectedNedFromBody(pose, model).transpose();
  Vector3<T> from_platform_in_ned = ned_from_ecef * (target_in_ecef_m - platform_in_ecef_m);
  if (model.latency) {
    from_platform_in_ned -= Vector3<T>(pose.vel_north_mps, pose.vel_east_mps, pose.vel_down_mps) *
                            model.time_offset;
  }
  const Vector3<T> offset_in_body = body_from_ned * from_platform_in_ned - model.lever_arm_in_body_m;
  const T distance = offset_in_body.norm();
  GimbalReading<T> reading;
  reading.range_m = (distance - model.range_bias) / model.range_scale_factor;
  const Vector3<T> u = model.gimbal_misalignment.transpose() * (offset_in_body / distance);
  const T st = sin(model.axis_tilt), ct = cos(model.axis_tilt);
  const T sc = sin(model.collimation), cc = cos(model.collimation);
  const T cos_a = std::min(T(1), std::max(T(-1), (u.z() + st * sc) / (ct * cc)));
  const T a = acos(cos_a);
  const T v_x = sin(a) * cc, v_y = -ct * sc - st * cos(a) * cc;
  T beta = atan2(u.y(), u.x()) - atan2(v_y, v_x);
  // Into (-pi, pi]: the encoder's range, and 0 for a line of sight straight down.
  if (beta > T(std::numbers::pi)) beta -= T(2 * std::numbers::pi);
  if (beta <= T(-std::numbers::pi)) beta += T(2 * std::numbers::pi);
  reading.gimbal_azimuth_rad = beta;
  reading.gimbal_pitch_rad = a - model.pitch_index;
  return reading;
}

}  // namespace eocal::geo
