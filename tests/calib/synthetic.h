// Synthetic calibration flights made with the one model, for the calib tests.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/calib/simulate/simulation.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib::testing {

using geo::kRadPerDeg;

/// The paper's Table 1 installation errors (section 3.1.2); every other term 0.
inline geo::SensorVector PaperTable1Errors() { return geo::PaperAnglesDeg(0.3, -0.05, 0.2, -0.2, 0.1); }

/// The paper's five angles of `values`, as a vector over the default layout.
inline Eigen::VectorXd Angles(const geo::SensorVector& values) {
  return ParameterLayout::PaperAngles().Gather(values);
}

/// A platform pose `east_m`, `north_m` from the point `origin`, at `height_m`
/// above it, with the given attitude (degrees).
inline geo::Sighting PoseAt(const geo::EnuFrame& frame, double east_m, double north_m,
                            double up_m, double roll_deg, double pitch_deg, double yaw_deg) {
  const geo::Geodetic g = geo::GeodeticFromEcef(frame.EcefFromEnu({east_m, north_m, up_m}));
  geo::Sighting s;
  s.lat_rad = g.lat_rad;
  s.lon_rad = g.lon_rad;
  s.height_m = g.height_m;
  s.roll_rad = roll_deg * kRadPerDeg;
  s.pitch_rad = pitch_deg * kRadPerDeg;
  s.yaw_rad = yaw_deg * kRadPerDeg;
  return s;
}

/// Poses of a well-posed calibration flight 3 km above a point: four
/// straight lines (north, south, east and west of it, flown in four headings,
/// wings rocking by a degree) and a 3 km orbit banked 30 degrees in each
/// direction. 4 x `per_line` + 2 x `per_line` poses.
inline std::vector<geo::Sighting> WellPosedPoses(const geo::EnuFrame& frame, int per_line = 30) {
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < per_line; ++k) {
    const double along = -5000 + 10000.0 * (k + 0.5) / per_line;
    const double rock = std::sin(0.7 * k);
    poses.push_back(PoseAt(frame, along, 2500, 3000, rock, 1.5, 90));     // north, eastbound
    poses.push_back(PoseAt(frame, -along, -2500, 3000, rock, 1.5, 270));  // south, westbound
    poses.push_back(PoseAt(frame, 2500, -along, 3000, rock, 1.5, 180));   // east, southbound
    poses.push_back(PoseAt(frame, -2500, along, 3000, rock, 1.5, 0));     // west, northbound
  }
  for (int k = 0; k < per_line; ++k) {
    const double t = 2 * std::numbers::pi * k / per_line;
    // Clockwise seen from above (right turn, right wing down) and the reverse.
    poses.push_back(PoseAt(frame, 3000 * std::sin(t), 3000 * std::cos(t), 3000, 30, 2,
                           t / kRadPerDeg + 90));
    poses.push_back(PoseAt(frame, 3000 * std::sin(-t), 3000 * std::cos(-t), 3000, -30, 2,
                           -t / kRadPerDeg - 90));
  }
  return poses;
}

/// Level flight on one heading (north), along a line 2.5 km east of the point.
inline std::vector<geo::Sighting> LevelOneHeadingPoses(const geo::EnuFrame& frame, int n = 120) {
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < n; ++k) {
    poses.push_back(PoseAt(frame, 2500, -6000 + 12000.0 * (k + 0.5) / n, 3000, 0, 0, 0));
  }
  return poses;
}

/// The problem of sighting `point` from every pose with installation errors
/// `truth`, plus `noise` (one draw per measurement from `seed`).
inline CalibrationProblem MakeProblem(const Target& point,
                                      const std::vector<geo::Sighting>& poses,
                                      const geo::SensorVector& truth,
                                      const geo::SightingNoise& noise, std::uint64_t seed) {
  CalibrationProblem p;
  p.targets = {point};
  p.has_motion = true;  // the poses' velocities and rates (zero unless MovingPose set them)
  const Eigen::Vector3d target = geo::EcefFromGeodetic(point.position);
  std::mt19937_64 rng(seed);
  std::size_t line = 2;
  for (const geo::Sighting& pose : poses) {
    Observation o;
    o.sighting = SightingOf(pose, target, truth);
    AddNoise(noise, rng, o.sighting);
    o.target = 0;
    o.line = line++;
    p.observations.push_back(o);
  }
  return p;
}

/// Today's instruments (issue 9's "modern" noise): a post-processed GNSS/IMU
/// (3 cm horizontal, 5 cm vertical, 0.005 deg roll and pitch, 0.008 deg
/// heading), a 17-bit gimbal (0.003 deg) and a 0.5 m laser; at 45 deg of
/// latitude 3 cm is 2.7e-7 deg of latitude and 3.8e-7 deg of longitude.
/// examples/noise_modern.yaml holds the same figures.
inline geo::SightingNoise ModernNoise() {
  geo::SightingNoise n;
  n[geo::Quantity::kLat] = 2.7e-7 * kRadPerDeg;
  n[geo::Quantity::kLon] = 3.8e-7 * kRadPerDeg;
  n[geo::Quantity::kHeight] = 0.05;
  n[geo::Quantity::kRoll] = n[geo::Quantity::kPitch] = 0.005 * kRadPerDeg;
  n[geo::Quantity::kYaw] = 0.008 * kRadPerDeg;
  n[geo::Quantity::kGimbalAzimuth] = n[geo::Quantity::kGimbalPitch] = 0.003 * kRadPerDeg;
  n[geo::Quantity::kRange] = 0.5;
  return n;
}

/// A pose moving at `speed_mps` along `track_deg` (from north), with the
/// attitude rates given: what a POS logs on a line or an orbit.
inline geo::Sighting MovingPose(const geo::EnuFrame& frame, double east_m, double north_m, double up_m,
                                double roll_deg, double pitch_deg, double yaw_deg, double speed_mps,
                                double track_deg, double roll_rate_dps, double yaw_rate_dps) {
  geo::Sighting s = PoseAt(frame, east_m, north_m, up_m, roll_deg, pitch_deg, yaw_deg);
  s.vel_north_mps = speed_mps * std::cos(track_deg * kRadPerDeg);
  s.vel_east_mps = speed_mps * std::sin(track_deg * kRadPerDeg);
  s.roll_rate_rps = roll_rate_dps * kRadPerDeg;
  s.yaw_rate_rps = yaw_rate_dps * kRadPerDeg;
  return s;
}

/// A flight that determines every term of the catalogue: lines north,
/// south, east and west of the point in four headings, each at two speeds
/// (40 and 80 m/s: lever_arm_x_m against time_offset_s) and two heights
/// (1.5 and 3.5 km: range_bias_m against range_scale_ppm and lever_arm_z_m),
/// wings rocking; and orbits of 3 km either way banked 25 deg at 60 m/s,
/// which sweep the gimbal azimuth (gimbal_pitch_index against gimbal_pitch)
/// and tilt the body (pos_yaw against gimbal_azimuth). 16 x `per_line` + 2 x
/// `per_orbit` poses, with velocities and rates.
inline std::vector<geo::Sighting> EveryTermPoses(const geo::EnuFrame& frame, int per_line = 20,
                                                 int per_orbit = 60) {
  std::vector<geo::Sighting> poses;
  for (const double speed : {40.0, 80.0}) {
    for (const double up : {1500.0, 3500.0}) {
      for (int k = 0; k < per_line; ++k) {
        const double along = -5000 + 10000.0 * (k + 0.5) / per_line;
        const double rock = 2 * std::sin(0.7 * k), rock_rate = 2 * 0.7 * std::cos(0.7 * k) * speed / 500;
        poses.push_back(MovingPose(frame, along, 2500, up, rock, 1.5, 92, speed, 90, rock_rate, 0));
        poses.push_back(MovingPose(frame, -along, -2500, up, rock, 1.5, 268, speed, 270, rock_rate, 0));
        poses.push_back(MovingPose(frame, 2500, -along, up, rock, 1.5, 182, speed, 180, rock_rate, 0));
        poses.push_back(MovingPose(frame, -2500, along, up, rock, 1.5, 358, speed, 0, rock_rate, 0));
      }
    }
  }
  const double v = 60, r = 3000, yaw_rate_dps = v / r / kRadPerDeg;
  for (int k = 0; k < per_orbit; ++k) {
    const double t = 2 * std::numbers::pi * k / per_orbit;
    poses.push_back(MovingPose(frame, r * std::sin(t), r * std::cos(t), 3000, 25, 2, t / kRadPerDeg + 90, v,
                               t / kRadPerDeg + 90, 0, yaw_rate_dps));
    poses.push_back(MovingPose(frame, r * std::sin(-t), r * std::cos(-t), 2000, -25, 2, -t / kRadPerDeg - 90, v,
                               -t / kRadPerDeg - 90, 0, -yaw_rate_dps));
  }
  return poses;
}

/// Every term non-zero, at sizes a real platform might have.
inline geo::SensorVector EveryTermTruth() {
  geo::SensorVector e = geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
  geo::At(e, geo::Term::kGimbalPitchIndex) = 0.04 * kRadPerDeg;
  geo::At(e, geo::Term::kGimbalCollimation) = -0.03 * kRadPerDeg;
  geo::At(e, geo::Term::kGimbalAxisTilt) = 0.02 * kRadPerDeg;
  geo::At(e, geo::Term::kRangeBias) = 3.0;
  geo::At(e, geo::Term::kRangeScale) = 40e-6;
  geo::At(e, geo::Term::kLeverArmX) = 0.6;
  geo::At(e, geo::Term::kLeverArmY) = -0.25;
  geo::At(e, geo::Term::kLeverArmZ) = 0.4;
  geo::At(e, geo::Term::kTimeOffset) = 0.05;
  return e;
}

/// The paper's simulated control point (section 3.1.2).
inline Target PaperSimulationPoint() {
  return {"CP", {33.980849 * kRadPerDeg, 107.523239 * kRadPerDeg, 3132.10}, 0.0};
}

}  // namespace eocal::calib::testing
