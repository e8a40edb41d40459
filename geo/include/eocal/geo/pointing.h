// The model run backwards: where the gimbal must point, and what the laser
// reads, for a platform to sight a known target. Simulation uses it to make
// the encoder angles and ranges that a misaligned platform would report.
#pragma once

#include <cmath>

#include "eocal/geo/model.h"

namespace eocal::geo {

/// What the gimbal encoders and the rangefinder read when the line of sight
/// is on a target.
template <typename T>
struct GimbalReading {
  T gimbal_azimuth_rad{0};  ///< beta in (-pi, pi]
  T gimbal_pitch_rad{0};    ///< alpha in [0, pi]
  T range_m{0};             ///< distance from the gimbal centre to the target (m)
};

/// Inverts TargetInEcef for the gimbal angles and the range. `pose` gives the
/// platform position and attitude (its gimbal and range fields are ignored);
/// `platform_in_ecef_m` is its position from EcefFromGeodetic. With
///   u = gimbal_misalignment^T * (ned_from_body'^T * ecef_from_ned^T * (target - platform)
///       - lever_arm) / range
/// the unit line of sight in the gimbal's base frame, beta = atan2(u_y, u_x)
/// and alpha = arccos(u_z). Straight down (u_x = u_y = 0) gives beta = 0.
/// Feeding the reading back through TargetInEcef returns the target.
template <typename T>
GimbalReading<T> PointAt(const SightingT<T>& pose, const Vector3<T>& platform_in_ecef_m,
                         const Vector3<T>& target_in_ecef_m, const SensorModelT<T>& model,
                         const Vector3<T>& lever_arm_in_body_m) {
  using std::acos;
  using std::atan2;
  using std::max;
  using std::min;
  const Matrix3<T> ned_from_ecef = EcefFromNed(pose.lat_rad, pose.lon_rad).transpose();
  const Matrix3<T> body_from_ned = CorrectedNedFromBody(pose, model).transpose();
  const Vector3<T> offset_in_body =
      body_from_ned * (ned_from_ecef * (target_in_ecef_m - platform_in_ecef_m)) -
      lever_arm_in_body_m;
  GimbalReading<T> reading;
  reading.range_m = offset_in_body.norm();
  const Vector3<T> u = model.gimbal_misalignment.transpose() * (offset_in_body / reading.range_m);
  reading.gimbal_azimuth_rad = atan2(u.y(), u.x());
  reading.gimbal_pitch_rad = acos(min(T(1), max(T(-1), u.z())));
  return reading;
}

}  // namespace eocal::geo
