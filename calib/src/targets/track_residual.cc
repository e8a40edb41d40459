#include "eocal/calib/targets/track_residual.h"

#include <cmath>
#include <numbers>

namespace eocal::calib {

TrackResidual InTrackFrame(const geo::Sighting& s, const Eigen::Vector3d& error_enu_m, bool has_motion) {
  TrackResidual r;
  r.speed_mps = has_motion ? std::hypot(s.vel_north_mps, s.vel_east_mps) : 0.0;
  const double track = r.speed_mps > 1 ? std::atan2(s.vel_east_mps, s.vel_north_mps) : s.yaw_rad;
  const double two_pi = 2 * std::numbers::pi;
  r.track_rad = std::fmod(std::fmod(track, two_pi) + two_pi, two_pi);
  const double sin_t = std::sin(track), cos_t = std::cos(track);
  r.along_m = error_enu_m.x() * sin_t + error_enu_m.y() * cos_t;
  r.cross_m = error_enu_m.x() * cos_t - error_enu_m.y() * sin_t;
  r.up_m = error_enu_m.z();
  return r;
}

}  // namespace eocal::calib
