// One laser-ranged sighting, as the POS, the gimbal encoders and the laser
// rangefinder report it. SI units and radians: degrees exist only in files.
#pragma once

#include <Eigen/Core>

namespace eocal::geo {

/// A sighting's nine measured quantities. Templated so that the measurements
/// themselves can be differentiated (covariance propagation).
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

  /// The same sighting in another scalar type (double -> ceres::Jet, say).
  template <typename U>
  SightingT<U> Cast() const {
    return {U(lat_rad),   U(lon_rad), U(height_m),           U(roll_rad),
            U(pitch_rad), U(yaw_rad), U(gimbal_azimuth_rad), U(gimbal_pitch_rad),
            U(range_m)};
  }
};

using Sighting = SightingT<double>;

}  // namespace eocal::geo
