// The random errors of a sighting's nine measurements.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "eocal/geo/units.h"

namespace eocal::geo {

/// 1-sigma random errors of the nine measurements of a sighting, assumed
/// independent and normal, in eocal's internal units (radians, metres). The
/// defaults are the paper's Table 1: platform latitude 0.0001 deg and
/// longitude 0.00012 deg (Table 1 labels the second "Altitude"; each is
/// about 10 m), height 10 m; POS roll and pitch 0.02 deg, yaw 0.05 deg;
/// gimbal azimuth and pitch 0.027 deg; laser range 5 m.
struct SightingNoise {
  double lat_rad = 0.0001 * kRadPerDeg;
  double lon_rad = 0.00012 * kRadPerDeg;
  double height_m = 10;
  double roll_rad = 0.02 * kRadPerDeg;
  double pitch_rad = 0.02 * kRadPerDeg;
  double yaw_rad = 0.05 * kRadPerDeg;
  double gimbal_azimuth_rad = 0.027 * kRadPerDeg;
  double gimbal_pitch_rad = 0.027 * kRadPerDeg;
  double range_m = 5;

  /// The nine sigmas in SightingT's field order (radians, metres).
  Eigen::Matrix<double, 9, 1> AsVector() const {
    Eigen::Matrix<double, 9, 1> v;
    v << lat_rad, lon_rad, height_m, roll_rad, pitch_rad, yaw_rad, gimbal_azimuth_rad,
        gimbal_pitch_rad, range_m;
    return v;
  }
  /// Sets the nine sigmas from AsVector() order.
  void FromVector(const Eigen::Matrix<double, 9, 1>& v) {
    lat_rad = v[0], lon_rad = v[1], height_m = v[2], roll_rad = v[3], pitch_rad = v[4];
    yaw_rad = v[5], gimbal_azimuth_rad = v[6], gimbal_pitch_rad = v[7], range_m = v[8];
  }
};

/// How each sigma is named in files (the measurement column it belongs to)
/// and the factor from file units to internal units, in AsVector() order.
struct NoiseKey {
  std::string_view key;
  double internal_per_file_unit;
};
inline constexpr std::array<NoiseKey, 9> kNoiseKeys{{
    {"lat_deg", kRadPerDeg},
    {"lon_deg", kRadPerDeg},
    {"height_m", 1.0},
    {"roll_deg", kRadPerDeg},
    {"pitch_deg", kRadPerDeg},
    {"yaw_deg", kRadPerDeg},
    {"gimbal_azimuth_deg", kRadPerDeg},
    {"gimbal_pitch_deg", kRadPerDeg},
    {"range_m", 1.0},
}};

}  // namespace eocal::geo
