// A geo-location error in the aircraft's own frame of motion: along the
// track, across it (to the right) and up. Missing terms show there as
// they are: a latency as an along-track error of -v dt on every heading
// (the logged state is behind the aircraft), a lever arm or a yaw error as
// one that turns with the heading. The report plots these against what the
// terms vary with.
#pragma once

#include <Eigen/Core>

#include "eocal/geo/sighting.h"

namespace eocal::calib {

struct TrackResidual {
  double along_m = 0;     ///< along the track (forward +)
  double cross_m = 0;     ///< across it (right of the track +)
  double up_m = 0;
  double track_rad = 0;   ///< from north, to the east, in [0, 2 pi)
  double speed_mps = 0;   ///< ground speed (0 without motion columns)
};

/// `error_enu_m` (target minus point, east-north-up) of sighting `s` in its
/// track frame. The track is the velocity's direction when `has_motion` and
/// the ground speed is over 1 m/s, else the heading (yaw).
TrackResidual InTrackFrame(const geo::Sighting& s, const Eigen::Vector3d& error_enu_m, bool has_motion);

}  // namespace eocal::calib
