// The noise file (`calibrate --noise`): the 1-sigma random errors of the
// nine measurements, keyed by the measurement column they belong to, in that
// column's units (degrees or metres):
//
//   format: eocal-noise/1
//   noise: { lat_deg: 0.0001, lon_deg: 0.00012, height_m: 10, roll_deg: 0.02,
//            pitch_deg: 0.02, yaw_deg: 0.05, gimbal_azimuth_deg: 0.027,
//            gimbal_pitch_deg: 0.027, range_m: 5 }
//
// All nine keys are required; each value is finite and >= 0, at least one > 0.
#pragma once

#include <string>
#include <string_view>

#include "eocal/geo/sighting_noise.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

inline constexpr std::string_view kNoiseFormat = "eocal-noise/1";

/// Reads a noise file. Throws InputError naming the line and column of a
/// missing key, a bad value or a wrong format.
geo::SightingNoise ReadNoiseFile(const std::string& path);

/// The nine sigmas of the map `node` in `file` (keys and rules as above).
geo::SightingNoise ReadNoiseMap(const YamlFile& file, const YAML::Node& node,
                                std::string_view where);

/// `noise` in file units, as a YAML flow map keyed by the column names.
std::string NoiseYamlMap(const geo::SightingNoise& noise);

}  // namespace eocal::io
