// A POS trajectory sampled at 50-200 Hz, and the state at a time between
// two of its records (docs/command_line.md, sightings): what `eocal sightings` puts
// in each event's row.
//
// Position: a cubic Hermite in time between the two bracketing records, in
// ECEF (a Cartesian frame: not linearly in degrees), with the tangent at
// each record the derivative at it of the parabola through it and its two
// neighbours (second-order for uneven spacing; one-sided at the ends of the
// trajectory). Velocity is the derivative of that cubic, in the NED frame
// at the interpolated point.
//
// Attitude: the rotation ned_from_body = Rz(yaw) Ry(pitch) Rx(roll) of each
// record, interpolated by quaternion slerp (Eigen's), then back to the ZYX
// Euler angles, yaw in [0, 2 pi): a yaw through north is a short turn, not a
// spin the other way. The Euler-angle rates are the derivative of a cubic
// Hermite of the angles (yaw unwrapped across the records), tangents as for
// the position: the rates that the latency term multiplies (model.h).
#pragma once

#include <Eigen/Core>

#include "eocal/geo/wgs84.h"

namespace eocal::geo {

/// One record of a trajectory: the POS reference point and its attitude.
struct PoseRecord {
  double time_s = 0;
  Geodetic position;      ///< WGS-84, radians and metres
  double roll_rad = 0;    ///< phi
  double pitch_rad = 0;   ///< theta
  double yaw_rad = 0;     ///< psi: true heading
};

/// The state at a time between two records.
struct InterpolatedPose {
  Geodetic position;
  double roll_rad = 0, pitch_rad = 0;
  double yaw_rad = 0;                                  ///< in [0, 2 pi)
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();  ///< north, east, down
  /// d(roll)/dt, d(pitch)/dt, d(yaw)/dt (rad/s): the Euler angles' rates.
  Eigen::Vector3d euler_rates_rps = Eigen::Vector3d::Zero();
};

/// The state at `time_s`, which lies in [r1.time_s, r2.time_s], r1 before
/// r2. `r0` (before r1) and `r3` (after r2) are the neighbours that give the
/// tangents, or null at an end of the trajectory. Times strictly increase
/// from r0 to r3.
InterpolatedPose InterpolatePose(const PoseRecord* r0, const PoseRecord& r1, const PoseRecord& r2,
                                 const PoseRecord* r3, double time_s);

/// The ZYX Euler angles (roll, pitch, yaw; yaw in [0, 2 pi)) of the rotation
/// ned_from_body = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d EulerAnglesOf(const Eigen::Matrix3d& ned_from_body);

}  // namespace eocal::geo
