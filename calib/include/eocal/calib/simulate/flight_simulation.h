// Flying a scenario: the sightings a platform with known installation errors
// makes along the scenario's lines and orbits, then the sensors' noise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/geo/scenario.h"
#include "eocal/geo/trajectory.h"

namespace eocal::calib {

/// The noise-free flight: every sighting the gimbal could make, as the
/// sensors would read it without noise (the attitude's slowly varying part
/// included: it is part of the geometry).
struct SimulatedFlight {
  CalibrationProblem problem;          ///< observations in time order
  std::vector<bool> for_validation;    ///< per observation: on a validation route
  std::size_t dropped_by_gimbal_limits = 0;
  /// The true POS trajectory (FlightOptions::trajectory_rate_hz > 0): the
  /// state the aircraft was in, without the POS's noise, at times k / rate
  /// along each line and orbit and `trajectory_margin_s` beyond its ends.
  /// Between two of them (the turn) there are no records.
  std::vector<geo::PoseRecord> trajectory;
};

struct FlightOptions {
  /// Records per second of SimulatedFlight::trajectory; 0: none.
  double trajectory_rate_hz = 0;
  /// How far before and after each line or orbit the trajectory goes, so
  /// that an event stamped a latency early still lies between two records.
  /// At most half the scenario's turn_s, so that the records of one line
  /// never overlap the next's.
  double trajectory_margin_s = 2;
};

/// Flies `scenario`; `seed` draws the attitude's random part. Observations
/// are numbered line = index + 2, as in the measurements file simulate
/// writes. The observations do not depend on `options`.
SimulatedFlight FlyScenario(const geo::Scenario& scenario, std::uint64_t seed,
                            const FlightOptions& options = {});

/// One noisy copy of a flight: the scenario's noise on every measurement
/// and its outlier model on the ranges.
struct NoisyFlight {
  /// The sightings with noise, and the control points as surveyed: a point
  /// with sigma_m > 0 is where a survey of that sigma put it (the truth plus
  /// a fresh N(0, sigma^2) per axis, east-north-up), as a user's file has it.
  CalibrationProblem problem;
  std::vector<std::size_t> outliers;  ///< observations whose range was shortened
  /// Per control point: its survey error (surveyed minus true, m ENU).
  std::vector<Eigen::Vector3d> survey_errors_enu_m;
};

/// The flight's sightings with the scenario's noise and outliers, and its
/// control points with their survey errors, drawn from `rng` (the noise
/// first, then the surveys, so that points without a sigma draw nothing).
NoisyFlight AddMeasurementNoise(const SimulatedFlight& flight, const geo::Scenario& scenario,
                                std::mt19937_64& rng);

/// The indices of the solve (false) or validation (true) observations.
std::vector<std::size_t> ObservationsFor(const SimulatedFlight& flight, bool validation);

}  // namespace eocal::calib
