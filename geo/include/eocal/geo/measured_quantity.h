// The measured quantities of a sighting: the one place that names them.
//
// Each row is a column of the measurements file (docs/formats.md,
// docs/formats.md): its name, the unit it carries there, the scale to
// eocal's internal units, the values the reader accepts, whether it has a
// random error (a key of the noise file, with the paper's Table 1 as its
// default sigma) and to which group of instruments it belongs. The reader
// and writer of the measurements file, the noise file, the noise
// propagation and the simulation's noise take the quantities from here. A
// new measured column is a row here and its field in SightingT (sighting.h,
// which checks that the two agree).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string_view>

#include "eocal/geo/units.h"

namespace eocal::geo {

/// A measured quantity, in the order of SightingT's fields and of the
/// measurements file's columns as eocal writes them. The quantities with a
/// random error come first.
enum class Quantity : int {
  kLat = 0,            ///< B: platform geodetic latitude
  kLon = 1,            ///< L: platform longitude
  kHeight = 2,         ///< H: platform ellipsoidal height
  kRoll = 3,           ///< phi: POS roll
  kPitch = 4,          ///< theta: POS pitch
  kYaw = 5,            ///< psi: POS yaw (heading)
  kGimbalAzimuth = 6,  ///< beta: gimbal azimuth encoder
  kGimbalPitch = 7,    ///< alpha: gimbal pitch encoder
  kRange = 8,          ///< laser range
  kVelNorth = 9,       ///< platform velocity north
  kVelEast = 10,       ///< east
  kVelDown = 11,       ///< down
  kRollRate = 12,      ///< d(phi)/dt, the logged Euler angle's rate
  kPitchRate = 13,     ///< d(theta)/dt
  kYawRate = 14,       ///< d(psi)/dt
  kCount               ///< not a quantity: how many there are
};
inline constexpr int kNumQuantities = static_cast<int>(Quantity::kCount);

/// Which instrument a quantity comes from: the groups of the noise model
/// (a variance factor per group, docs/formats.md, noise).
enum class QuantityGroup {
  kPosPosition,  ///< the POS's position (GNSS)
  kPosAttitude,  ///< the POS's attitude (IMU)
  kGimbal,       ///< the gimbal's encoders
  kLaser,        ///< the laser rangefinder
  kMotion,       ///< the POS's velocity and rates: optional, all six or none, taken as exact
};

/// The values a reader accepts, in file units: lo < x < hi, or <= where closed.
struct Accepted {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true, hi_closed = true;
  /// What the reader says of a value outside them.
  std::string_view outside;
  constexpr bool Holds(double x) const {
    return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
  }
};

struct QuantityInfo {
  Quantity quantity;
  std::string_view column;        ///< the measurements file's column, also the noise file's key
  std::string_view unit;          ///< in files: "deg", "m", "m/s", "deg/s"
  double internal_per_file_unit;  ///< internal value = file value * this
  double file_per_internal_unit;  ///< file value = internal value * this (what writers multiply by)
  QuantityGroup group;
  /// Has a random error, with a sigma in the noise file (keyed by `column`).
  bool noisy;
  /// The default sigma (file units): the paper's Table 1 (latitude 0.0001
  /// and longitude 0.00012 deg, about 10 m each; height 10 m; roll and
  /// pitch 0.02, yaw 0.05 deg; gimbal 0.027 deg; range 5 m). 0 if not noisy.
  double table1_sigma;
  Accepted accepted;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr std::array<QuantityInfo, kNumQuantities> kQuantities{{
    {Quantity::kLat, "lat_deg", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosPosition, true, 0.0001,
     {-90, 90, true, true, "latitude outside [-90, 90] degrees"}},
    {Quantity::kLon, "lon_deg", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosPosition, true, 0.00012,
     {-180, 360, true, false, "longitude outside [-180, 360) degrees"}},
    {Quantity::kHeight, "height_m", "m", 1.0, 1.0, QuantityGroup::kPosPosition, true, 10, {}},
    {Quantity::kRoll, "roll_deg", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosAttitude, true, 0.02,
     {-90, 90, true, true, "roll beyond +/-90 degrees is not flight"}},
    {Quantity::kPitch, "pitch_deg", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosAttitude, true, 0.02,
     {-90, 90, true, true, "pitch beyond +/-90 degrees is not flight"}},
    {Quantity::kYaw, "yaw_deg", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosAttitude, true, 0.05,
     {-360, 360, true, true, "yaw beyond +/-360 degrees"}},
    {Quantity::kGimbalAzimuth, "gimbal_azimuth_deg", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kGimbal, true, 0.027,
     {-360, 360, true, true, "gimbal azimuth beyond +/-360 degrees"}},
    {Quantity::kGimbalPitch, "gimbal_pitch_deg", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kGimbal, true, 0.027,
     {-180, 180, true, true, "gimbal pitch beyond +/-180 degrees"}},
    {Quantity::kRange, "range_m", "m", 1.0, 1.0, QuantityGroup::kLaser, true, 5,
     {0, kInf, false, true, "range must be > 0 metres"}},
    // Beyond these an aircraft is not what the columns describe (a unit
    // slip: km/h, rad/s read as deg/s by 57x).
    {Quantity::kVelNorth, "vel_north_mps", "m/s", 1.0, 1.0, QuantityGroup::kMotion, false, 0,
     {-1000, 1000, true, true, "velocity beyond +/-1000 m/s is not an aircraft"}},
    {Quantity::kVelEast, "vel_east_mps", "m/s", 1.0, 1.0, QuantityGroup::kMotion, false, 0,
     {-1000, 1000, true, true, "velocity beyond +/-1000 m/s is not an aircraft"}},
    {Quantity::kVelDown, "vel_down_mps", "m/s", 1.0, 1.0, QuantityGroup::kMotion, false, 0,
     {-1000, 1000, true, true, "velocity beyond +/-1000 m/s is not an aircraft"}},
    {Quantity::kRollRate, "roll_rate_dps", "deg/s", kRadPerDeg, kDegPerRad, QuantityGroup::kMotion, false, 0,
     {-1000, 1000, true, true, "an attitude rate beyond +/-1000 deg/s is not an aircraft"}},
    {Quantity::kPitchRate, "pitch_rate_dps", "deg/s", kRadPerDeg, kDegPerRad, QuantityGroup::kMotion, false, 0,
     {-1000, 1000, true, true, "an attitude rate beyond +/-1000 deg/s is not an aircraft"}},
    {Quantity::kYawRate, "yaw_rate_dps", "deg/s", kRadPerDeg, kDegPerRad, QuantityGroup::kMotion, false, 0,
     {-1000, 1000, true, true, "an attitude rate beyond +/-1000 deg/s is not an aircraft"}},
}};

constexpr int IndexOf(Quantity q) { return static_cast<int>(q); }
constexpr const QuantityInfo& InfoOf(Quantity q) { return kQuantities[IndexOf(q)]; }

/// How many quantities have a random error: the first ones (checked below).
inline constexpr int kNumNoisy = [] {
  int n = 0;
  for (const QuantityInfo& row : kQuantities) n += row.noisy ? 1 : 0;
  return n;
}();

/// Whether `catalogue` is whole: row i is quantity i with a column and a
/// unit, no column twice, the noisy quantities first and the motion group
/// last (the optional columns). A row left out leaves a value-initialised
/// one (no column), which this finds.
template <std::size_t N>
constexpr bool QuantityCatalogueIsComplete(const std::array<QuantityInfo, N>& catalogue) {
  bool seen_exact = false, seen_motion = false;
  for (std::size_t i = 0; i < N; ++i) {
    const QuantityInfo& row = catalogue[i];
    if (static_cast<std::size_t>(row.quantity) != i || row.column.empty() || row.unit.empty() ||
        !(row.internal_per_file_unit > 0) || !(std::abs(row.internal_per_file_unit * row.file_per_internal_unit - 1) < 1e-15) ||
        (row.noisy && seen_exact) || (row.noisy != (row.table1_sigma > 0))) {
      return false;
    }
    if (seen_motion && row.group != QuantityGroup::kMotion) return false;
    seen_exact |= !row.noisy;
    seen_motion |= row.group == QuantityGroup::kMotion;
    for (std::size_t j = 0; j < i; ++j) {
      if (catalogue[j].column == row.column) return false;
    }
  }
  return true;
}
static_assert(QuantityCatalogueIsComplete(kQuantities),
              "kQuantities must have one row per Quantity, in order, the noisy ones first, the motion group last");

/// The quantities of the motion group: the optional columns that come together.
inline constexpr int kFirstMotion = [] {
  for (const QuantityInfo& row : kQuantities) {
    if (row.group == QuantityGroup::kMotion) return IndexOf(row.quantity);
  }
  return kNumQuantities;
}();
inline constexpr int kNumMotion = kNumQuantities - kFirstMotion;

}  // namespace eocal::geo
