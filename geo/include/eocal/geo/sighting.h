// One laser-ranged sighting, as the POS, the gimbal encoders and the laser
// rangefinder report it. SI units and radians: degrees exist only in files.
#pragma once

#include <Eigen/Core>
#include <array>
#include <type_traits>

#include "eocal/geo/measured_quantity.h"

namespace eocal::geo {

/// A sighting's measured quantities (measured_quantity.h: the nine with a
/// random error, and the platform's motion when the POS gives it), one
/// field per row of kQuantities, in its order. Templated so that the
/// measurements themselves can be differentiated (covariance propagation).
/// The motion (velocity and the rates of the Euler angles) is taken as
/// exact: only the latency term (time_offset_s) uses it, and zero when the
/// file has no motion columns.
template <typename T>
struct SightingT {
  T lat_rad{0};             ///< B: platform geodetic latitude, [-pi/2, pi/2]
  T lon_rad{0};             ///< L: platform longitude
  T height_m{0};            ///< H: platform height above the WGS-84 ellipsoid (m)
  T roll_rad{0};            ///< phi: POS roll, + right wing down
  T pitch_rad{0};           ///< theta: POS pitch, + nose up
  T yaw_rad{0};             ///< psi: POS yaw (heading), 0 = north, + to the east
  T gimbal_azimuth_rad{0};  ///< beta: 0 = nose, + to the right
  T gimbal_pitch_rad{0};    ///< alpha: 0 = straight down (+Zb), + toward the nose
  T range_m{0};             ///< laser range (m), > 0
  T vel_north_mps{0};       ///< v_ned: platform velocity north (m/s)
  T vel_east_mps{0};        ///< east (m/s)
  T vel_down_mps{0};        ///< down (m/s)
  T roll_rate_rps{0};       ///< d(phi)/dt (rad/s): the rate of the logged Euler angle, not body p
  T pitch_rate_rps{0};      ///< d(theta)/dt (rad/s)
  T yaw_rate_rps{0};        ///< d(psi)/dt (rad/s), continuous through 0/2 pi

  /// The fields in kQuantities' order: what readers, writers and the noise
  /// loop over.
  static constexpr std::array<T SightingT::*, kNumQuantities> kFields{
      &SightingT::lat_rad,       &SightingT::lon_rad,        &SightingT::height_m,
      &SightingT::roll_rad,      &SightingT::pitch_rad,      &SightingT::yaw_rad,
      &SightingT::gimbal_azimuth_rad, &SightingT::gimbal_pitch_rad, &SightingT::range_m,
      &SightingT::vel_north_mps, &SightingT::vel_east_mps,   &SightingT::vel_down_mps,
      &SightingT::roll_rate_rps, &SightingT::pitch_rate_rps, &SightingT::yaw_rate_rps};
  T& operator[](Quantity q) { return this->*kFields[IndexOf(q)]; }
  const T& operator[](Quantity q) const { return this->*kFields[IndexOf(q)]; }

  /// The same sighting in another scalar type (double -> ceres::Jet, say).
  template <typename U>
  SightingT<U> Cast() const {
    return {U(lat_rad),       U(lon_rad),        U(height_m),       U(roll_rad),
            U(pitch_rad),     U(yaw_rad),        U(gimbal_azimuth_rad), U(gimbal_pitch_rad),
            U(range_m),       U(vel_north_mps),  U(vel_east_mps),   U(vel_down_mps),
            U(roll_rate_rps), U(pitch_rate_rps), U(yaw_rate_rps)};
  }
};

using Sighting = SightingT<double>;

// One field per quantity and nothing else (the duplicate check of
// calibrate's inputs hashes a sighting's bytes).
static_assert(std::is_standard_layout_v<Sighting> && sizeof(Sighting) == kNumQuantities * sizeof(double),
              "SightingT must have exactly one double field per row of kQuantities");

}  // namespace eocal::geo
