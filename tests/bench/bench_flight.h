// Synthetic calibration flights of any size for the benchmarks: lines north
// and south of one point at two speeds (40 and 80 m/s) and two heights
// (2.5 and 4.5 km), and banked turns around it, with velocities and attitude
// rates, so that every term of the catalogue is determined; Table 1 or
// today's noise. bench_calibrate and make_bench_calibration share it.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <numbers>
#include <random>
#include <vector>

#include "calib/synthetic.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/simulate/simulation.h"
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
  p.targets = {{"P3", {44.9523944 * kRadPerDeg, 124.5809611 * kRadPerDeg, 155}, 0.2}};
  const geo::EnuFrame frame(p.targets[0].position);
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
    o.target = 0;
    o.line = i + 2;
    p.observations.push_back(o);
  }
  return p;
}

/// n sightings of tie targets, a hundred each, on a grid 200 m apart, and of
/// three fixed control points (1 % of the sightings, at least ten each),
/// with the sensor terms `truth` and `noise`. Each target's sightings are
/// one orbit of it (2 or 4 km radius, 2.5 or 4.5 km up, banked 25 deg),
/// flown one target after another, as a tracker logs them. The tie targets come after the
/// control points, at their true positions (calib::Calibrate places them).
inline calib::CalibrationProblem TieTargetBenchFlight(std::size_t n, const geo::SensorVector& truth,
                                                      const geo::SightingNoise& noise) {
  calib::CalibrationProblem p;
  p.has_motion = true;
  const geo::Geodetic origin{44.9523944 * kRadPerDeg, 124.5809611 * kRadPerDeg, 155};
  const geo::EnuFrame frame(origin);
  const std::size_t per_control_point = std::max<std::size_t>(10, n / 300);
  const std::size_t ties = std::max<std::size_t>(1, (n - std::min(n, 3 * per_control_point)) / 100);
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(ties))));
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d enu(-3000.0 + 3000 * c, c == 1 ? 3000 : -3000, 150);
    std::string id(1, 'P');  // (not "P" + to_string: GCC 12 warns falsely, -Wrestrict)
    id += std::to_string(c + 1);
    p.targets.push_back({id, geo::GeodeticFromEcef(frame.EcefFromEnu(enu)), 0});
  }
  for (std::size_t t = 0; t < ties; ++t) {
    const Eigen::Vector3d enu(200.0 * static_cast<double>(t % side), 200.0 * static_cast<double>(t / side),
                              140 + 30 * std::sin(0.7 * static_cast<double>(t)));
    std::string id(1, 'T');
    id += std::to_string(t + 1);
    calib::Target tie{id, geo::GeodeticFromEcef(frame.EcefFromEnu(enu)), 0};
    tie.kind = calib::TargetKind::kTie;
    p.targets.push_back(tie);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::size_t targets = p.targets.size();
  for (std::size_t i = 0; i < n; ++i) {
    // The control points' sightings first, then each tie target's in turn.
    const std::size_t target = i < 3 * per_control_point ? i / per_control_point
                                                         : std::min(targets - 1, 3 + (i - 3 * per_control_point) / 100);
    const geo::EnuFrame at(p.targets[target].position);
    // Orbits of 2 and 4 km radius, 2.5 and 4.5 km up, target by target: the
    // gimbal's pitch varies, so that it is told from the POS yaw.
    const double t = std::numbers::pi * u(rng), speed = 60;
    const double radius = target % 2 ? 4000 : 2000, up = (target / 2) % 2 ? 4500 : 2500;
    const Eigen::Vector3d enu(radius * std::sin(t), radius * std::cos(t), up);
    const geo::Geodetic g = geo::GeodeticFromEcef(at.EcefFromEnu(enu));
    geo::Sighting pose;
    pose.lat_rad = g.lat_rad, pose.lon_rad = g.lon_rad, pose.height_m = g.height_m;
    const double yaw_deg = t / kRadPerDeg + 90;
    pose.roll_rad = 25 * kRadPerDeg, pose.pitch_rad = 1.5 * kRadPerDeg;
    pose.yaw_rad = std::fmod(yaw_deg + 720, 360) * kRadPerDeg;
    pose.vel_north_mps = speed * std::cos(yaw_deg * kRadPerDeg);
    pose.vel_east_mps = speed * std::sin(yaw_deg * kRadPerDeg);
    pose.yaw_rate_rps = speed / radius;
    calib::Observation o;
    o.sighting = calib::SightingOf(pose, at.origin_in_ecef_m(), truth);
    calib::AddNoise(noise, rng, o.sighting);
    o.sighting.yaw_rad = std::fmod(o.sighting.yaw_rad + 4 * std::numbers::pi, 2 * std::numbers::pi);
    o.target = static_cast<int>(target);
    o.line = i + 2;
    p.observations.push_back(o);
  }
  return p;
}

/// The observations of `p` as a tracker that moves between targets logs
/// them: one of each target's in turn (round robin, each target's in their
/// order), until every one is taken.
inline std::vector<calib::Observation> InTurnByTarget(const calib::CalibrationProblem& p) {
  std::vector<std::vector<std::size_t>> of(p.targets.size());
  for (std::size_t i = 0; i < p.observations.size(); ++i) of[p.observations[i].target].push_back(i);
  std::vector<calib::Observation> out;
  out.reserve(p.observations.size());
  for (std::size_t k = 0; out.size() < p.observations.size(); ++k) {
    for (const std::vector<std::size_t>& rows : of) {
      if (k < rows.size()) out.push_back(p.observations[rows[k]]);
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].line = i + 2;
  return out;
}

}  // namespace eocal::bench
