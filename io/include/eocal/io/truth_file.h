// The simulation truth (`truth.yaml`, written by `eocal simulate`):
//
//   format: eocal-truth/2
//   parameters_deg: { pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch }
//   terms: { key: value, ... }           # every other term, in its unit (docs/geometry.md, the terms)
//   noise: { lat_deg, ... range_m }      # the input sigmas used, keyed by column name
//   ... what else the simulation knows (scenario, seed, routes, drops, outliers)
//
// Format 1 (the five angles only) is still read.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/sighting_noise.h"

namespace eocal::io {

inline constexpr std::string_view kTruthKind = "eocal-truth";
inline constexpr int kTruthVersion = 2;

/// Writes the truth file atomically; the keys of the map `extra` follow.
void WriteTruthFile(const std::string& path, const geo::SensorVector& truth,
                    const geo::SightingNoise& noise, const YAML::Node& extra);

/// The true terms of a truth file (internal units). Throws InputError as the other readers.
geo::SensorVector ReadTruthFile(const std::string& path);

}  // namespace eocal::io
