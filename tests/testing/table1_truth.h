#pragma once

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/units.h"

namespace eocal::testing {

/// The paper's Table 1 installation errors (pos_yaw 0.3, pos_pitch -0.05,
/// pos_roll 0.2, gimbal_azimuth -0.2, gimbal_pitch 0.1 deg), every other
/// term zero: the truth of the scenarios that use truth_deg alone.
inline geo::SensorVector Table1Truth() {
  geo::SensorVector t = geo::SensorVector::Zero();
  const double deg = geo::kRadPerDeg;
  geo::At(t, geo::Term::kPosYaw) = 0.3 * deg;
  geo::At(t, geo::Term::kPosPitch) = -0.05 * deg;
  geo::At(t, geo::Term::kPosRoll) = 0.2 * deg;
  geo::At(t, geo::Term::kGimbalAzimuth) = -0.2 * deg;
  geo::At(t, geo::Term::kGimbalPitch) = 0.1 * deg;
  return t;
}

}  // namespace eocal::testing
