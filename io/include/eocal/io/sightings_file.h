// `eocal sightings`: a trajectory joined with the gimbal and laser events
// into a measurements file (docs/command_line.md, sightings).
//
// Events CSV: time_s, gimbal_azimuth_deg, gimbal_pitch_deg, range_m, and
// optional target_id, route; every column is passed through. The events
// fit in memory and may come in any order; the trajectory is read once, in
// order, in a fixed amount of memory. Output: the events' columns, in the
// events file's row order (or in time order: sort_by_time), then
// kSightingsColumns at each event's time.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "eocal/io/trajectory_file.h"

namespace eocal::io {

/// The columns `sightings` appends to each event's row.
inline constexpr const char* kSightingsColumns[] = {
    "lat_deg",      "lon_deg",      "height_m",      "roll_deg",      "pitch_deg",      "yaw_deg",
    "vel_north_mps", "vel_east_mps", "vel_down_mps", "roll_rate_dps", "pitch_rate_dps", "yaw_rate_dps"};

struct SightingsOptions {
  TrajectoryFormat format = TrajectoryFormat::kDetect;
  /// An event between two records further apart than this is in a gap.
  double max_gap_s = 0.1;
  /// Leave events in gaps out (counted and listed) instead of refusing them,
  /// and those before the first record or after the last.
  bool skip_gaps = false;
  /// Write the rows in time order (ties in the events file's order) instead
  /// of the events file's (the other commands read either).
  bool sort_by_time = false;
  /// Not empty: the trajectory's accuracy over time (an smrmsg or an
  /// accuracy CSV, io/accuracy_file.h), interpolated to each event into the
  /// per-row sigma columns (sigma_north_m ... sigma_yaw_deg) appended after
  /// the trajectory's; an event outside its span is bad input.
  std::string accuracy_path;
  /// Told, every 65536 events, how many of them have been joined.
  std::function<void(std::size_t joined, std::size_t events)> progress;
};

struct SightingsSummary {
  std::size_t events = 0;        ///< rows of the events file
  std::size_t written = 0;       ///< rows written
  std::size_t records = 0;       ///< trajectory records read
  TrajectoryFormat format = TrajectoryFormat::kCsv;
  std::vector<std::size_t> skipped_lines;  ///< events file lines left out (in a gap), in file order
  /// The first events line whose time is before the line above's (0: the
  /// events are in time order). Without sort_by_time the rows keep the
  /// events' order.
  std::size_t first_line_back_in_time = 0;
};

/// Writes the sightings of `events_path` on the trajectory `trajectory_path`
/// to `output_path` (atomically; never over an input). Throws InputError,
/// naming the file and line or record, for an event before the first record
/// or after the last, an event in a gap (without skip_gaps), a record that
/// goes back in time, a truncated SBET or a NaN in a record.
SightingsSummary WriteSightings(const std::string& trajectory_path, const std::string& events_path,
                                const std::string& output_path, const SightingsOptions& options = {});

}  // namespace eocal::io
