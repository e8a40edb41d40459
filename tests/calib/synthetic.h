// Synthetic calibration flights made with the one model, for the calib tests.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/calib/simulation.h"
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
inline CalibrationProblem MakeProblem(const ControlPoint& point,
                                      const std::vector<geo::Sighting>& poses,
                                      const geo::SensorVector& truth,
                                      const geo::SightingNoise& noise, std::uint64_t seed) {
  CalibrationProblem p;
  p.control_points = {point};
  const Eigen::Vector3d target = geo::EcefFromGeodetic(point.position);
  std::mt19937_64 rng(seed);
  std::size_t line = 2;
  for (const geo::Sighting& pose : poses) {
    Observation o;
    o.sighting = SightingOf(pose, target, truth);
    AddNoise(noise, rng, o.sighting);
    o.control_point = 0;
    o.line = line++;
    p.observations.push_back(o);
  }
  return p;
}

/// The paper's simulated control point (section 3.1.2).
inline ControlPoint PaperSimulationPoint() {
  return {"CP", {33.980849 * kRadPerDeg, 107.523239 * kRadPerDeg, 3132.10}, 0.0};
}

}  // namespace eocal::calib::testing
