// Synthetic calibration flights of any size for the benchmarks: lines north
// and south of one point at two speeds (40 and 80 m/s) and two heights
// (2.5 and 4.5 km), and banked turns around it, with velocities and attitude
// rates, so that every term of the catalogue is determined; Table 1 or
// today's noise. bench_calibrate and make_bench_calibration share it.
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include "calib/synthetic.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/simulation.h"
#include "eocal/geo/wgs84.h"

namespace eocal::bench {

using geo::kRadPerDeg;

/// Today's instruments' noise (examples/noise_modern.yaml): the tests' own.
using calib::testing::ModernNoise;

/// Every term non-zero, at plausible sizes.
inline geo::SensorVector EveryTermTruth() {
  geo::SensorVector e = geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
  geo::At(e, geo::Term::kGimbalPitchIndex) = 0.04 * kRadPerDeg;
  geo::At(e, geo::Term::kGimbalCollimation) = -0.03 * kRadPerDeg;
  geo::At(e, geo::Term::kGimbalAxisTilt) = 0.02 * kRadPerDeg;
  geo::At(e, geo::Term::kRangeBias) = 1.8;
  geo::At(e, geo::Term::kRangeScale) = 40e-6;
  geo::At(e, geo::Term::kLeverArmX) = 0.45;
  geo::At(e, geo::Term::kLeverArmZ) = 0.30;
  geo::At(e, geo::Term::kTimeOffset) = 0.045;
  return e;
}

/// n sightings of the paper's point P3 with the sensor terms `truth` and `noise`.
inline calib::CalibrationProblem BenchFlight(std::size_t n, const geo::SensorVector& truth,
                                             const geo::SightingNoise& noise) {
  calib::CalibrationProblem p;
  p.has_motion = true;
  p.control_points = {{"P3", {44.9523944 * kRadPerDeg, 124.5809611 * kRadPerDeg, 155}, 0.2}};
  const geo::EnuFrame frame(p.control_points[0].position);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const int kind = static_cast<int>(i % 3);
    const double speed = (i / 3) % 2 ? 40 : 80, up = (i / 6) % 2 ? 2500 : 4500;
    Eigen::Vector3d enu;
    double yaw_deg, roll_deg, roll_rate_dps = 0, yaw_rate_dps = 0;
    if (kind < 2) {
      enu = {5000 * u(rng), kind == 0 ? 2500.0 : -2500.0, up};
      yaw_deg = kind == 0 ? 90 : 270;
      roll_deg = u(rng), roll_rate_dps = 0.5 * u(rng);
    } else {
      const double t = std::numbers::pi * u(rng);
      enu = {3000 * std::sin(t), 3000 * std::cos(t), 3000}, yaw_deg = t / kRadPerDeg + 90, roll_deg = 25;
      yaw_rate_dps = speed / 3000 / kRadPerDeg;
    }
    const geo::Geodetic g = geo::GeodeticFromEcef(frame.EcefFromEnu(enu));
    geo::Sighting pose;
    pose.lat_rad = g.lat_rad, pose.lon_rad = g.lon_rad, pose.height_m = g.height_m;
    pose.roll_rad = roll_deg * kRadPerDeg, pose.pitch_rad = 1.5 * kRadPerDeg;
    pose.yaw_rad = std::fmod(yaw_deg + 360, 360) * kRadPerDeg;
    pose.vel_north_mps = speed * std::cos(yaw_deg * kRadPerDeg);
    pose.vel_east_mps = speed * std::sin(yaw_deg * kRadPerDeg);
    pose.roll_rate_rps = roll_rate_dps * kRadPerDeg;
    pose.yaw_rate_rps = yaw_rate_dps * kRadPerDeg;
    calib::Observation o;
    o.sighting = calib::SightingOf(pose, frame.origin_in_ecef_m(), truth);
    calib::AddNoise(noise, rng, o.sighting);
    // As a POS logs it: yaw in [0, 360) deg.
    o.sighting.yaw_rad = std::fmod(o.sighting.yaw_rad + 4 * std::numbers::pi, 2 * std::numbers::pi);
    o.control_point = 0;
    o.line = i + 2;
    p.observations.push_back(o);
  }
  return p;
}

}  // namespace eocal::bench
