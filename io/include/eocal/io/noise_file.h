// The noise file (`calibrate --noise`): the 1-sigma random errors of the
// nine measurements, keyed by the measurement column they belong to, in that
// column's units (degrees or metres), and (format 2) the correlation time of
// each column whose error is correlated in time (docs/formats.md):
//
//   format: eocal-noise/2
//   noise: { lat_deg: 0.0001, lon_deg: 0.00012, height_m: 10, roll_deg: 0.02,
//            pitch_deg: 0.02, yaw_deg: 0.05, gimbal_azimuth_deg: 0.027,
//            gimbal_pitch_deg: 0.027, range_m: 5 }
//   correlation_time_s: { lat_deg: 300, lon_deg: 300, height_m: 300,
//                         roll_deg: 100, pitch_deg: 100, yaw_deg: 100 }
//
// All nine noise keys are required; each value is finite and >= 0, at least
// one > 0. correlation_time_s is optional, any of the nine keys, each finite
// and >= 0 (absent or 0: independent); format 1 has none.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "eocal/geo/sighting_noise.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

inline constexpr std::string_view kNoiseKind = "eocal-noise";
/// The format a file without correlation times is written in (every
/// reader of eocal's reads it), and the one with them.
inline constexpr std::string_view kNoiseFormat = "eocal-noise/1";
inline constexpr std::string_view kCorrelatedNoiseFormat = "eocal-noise/2";

/// Reads a noise file (format 1 or 2), or the `noise_estimated` block of a
/// calibration file (calibrate --estimate-noise: a noise file's keys, with
/// the estimate's account beside them). Throws InputError naming the line
/// and column of a missing key, a bad value, an unknown key or a wrong
/// format.
geo::SightingNoise ReadNoiseFile(const std::string& path);

/// The noise the calibration file at `path` was solved with: its `noise`
/// echo (the estimate, after --estimate-noise), correlation times and all;
/// nothing for a file without one (format 1, or written before eocal
/// recorded it). Throws InputError for a bad echo, naming line and column.
std::optional<geo::SightingNoise> ReadCalibrationNoise(const std::string& path);

/// The nine sigmas of the map `node` in `file` (keys and rules as above),
/// with the correlation times of a `correlation_time_s` map inside it (as
/// a scenario's noise block and a calibration file's echo write them).
geo::SightingNoise ReadNoiseMap(const YamlFile& file, const YAML::Node& node,
                                std::string_view where);

/// `noise` in file units, as a YAML flow map keyed by the column names,
/// with a `correlation_time_s` map inside it for the correlated columns.
std::string NoiseYamlMap(const geo::SightingNoise& noise);

/// A whole noise file for `noise`: format 1 when nothing is correlated in
/// time (byte for byte what earlier versions wrote), format 2 otherwise.
std::string NoiseFileText(const geo::SightingNoise& noise);

}  // namespace eocal::io
