// Writing a gimbal and laser events file (docs/command_line.md, sightings), the
// input `eocal sightings` joins with a trajectory: what `eocal simulate
// --raw` writes. (Reading is WriteSightings', which passes every column
// through.)
#pragma once

#include <string>
#include <vector>

namespace eocal::io {

/// One event: when the gimbal and the laser read, in the POS's time, and
/// what they read.
struct Event {
  double time_s = 0;
  double gimbal_azimuth_rad = 0;
  double gimbal_pitch_rad = 0;
  double range_m = 0;  ///< 0: no laser range (written empty)
  std::string target_id;  ///< empty: the column is written empty
  std::string route;
};

/// Writes `events` in their order to `path`, atomically: time_s,
/// gimbal_azimuth_deg, gimbal_pitch_deg, range_m, target_id, route; numbers
/// in shortest round-trip form.
void WriteEvents(const std::string& path, const std::vector<Event>& events);

}  // namespace eocal::io
