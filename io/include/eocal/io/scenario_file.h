// The scenario file: a simulated calibration flight (examples/README.md
// documents every key with its unit).
//
//   format: eocal-scenario/1
//   name: ...                     seed: 1           speed_mps: 50     turn_s: 120
//   truth_deg: { pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch }
//   noise: { lat_deg, ... range_m }                 # optional, default Table 1
//   truth_terms: { key: value, ... }                # optional: the other terms' truth, in their units
//   lever_arm_m: [x, y, z]                          # optional (or lever_arm_x/y/z_m in truth_terms)
//   gimbal_limits: { pitch_min_deg, pitch_max_deg, azimuth_min_deg, azimuth_max_deg }
//   outliers: { fraction, shortfall_min_m, shortfall_max_m }
//   attitude: { crab_deg, roll_deg, pitch_deg: { mean, sigma, correlation_s } }
//   control_points: [ { id, lat_deg, lon_deg, height_m, sigma_m } ]
//   segments:
//     - { route, use: solve|validate, target, height_m,
//         line: { from: [lat_deg, lon_deg], to: [...], direction: forward|backward|both }
//         | orbit: { centre: [lat_deg, lon_deg], radius_m, direction: clockwise|counterclockwise, turns },
//         count | every_m | every_s, attitude: { ... overrides } }
#pragma once

#include <string>
#include <string_view>

#include "eocal/geo/scenario.h"

namespace eocal::io {

inline constexpr std::string_view kScenarioFormat = "eocal-scenario/1";

/// Reads a scenario file. Throws InputError naming the line and column of a
/// missing key, a wrong type, a value out of range or a target that names no
/// control point.
geo::Scenario ReadScenarioFile(const std::string& path);

}  // namespace eocal::io
