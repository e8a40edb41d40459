// The calibration as the flight goes on: the pipeline's estimate from the
// first sightings in flight order, at points along the solve set (what a
// report's convergence chart draws).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {

struct Convergence {
  std::vector<std::size_t> sightings;  ///< how many of the solve set, in flight order
  /// Per point: the paper's linear estimate (the five angles, the other
  /// terms held; the nonlinear estimate where the linear one is not sound),
  /// and the nonlinear one.
  std::vector<geo::SensorVector> linear, nonlinear;
  /// Per point: the nonlinear estimate's 1-sigma of each free term
  /// (internal units).
  std::vector<Eigen::VectorXd> nonlinear_std;
};

/// The stages of pipeline/solve.h (the refusals, the seed, the robust solve
/// and its covariance) on the first n of `solve` (indices into
/// problem.observations) in flight order (InFlightOrder), at `points` n
/// spread evenly over them (beyond kGeometricConvergenceAbove sightings,
/// geometrically: each point 1/sqrt(2) of the next, so that the points cost
/// about 3.4 solves of the whole set instead of 6.5), with `options`'
/// terms, noise and solver; a
/// point whose sightings cannot determine the terms yet (or whose solve
/// fails) is left out.
inline constexpr std::size_t kGeometricConvergenceAbove = 10000;

Convergence EstimatesAlongTheFlight(const CalibrationProblem& problem, const std::vector<std::size_t>& solve,
                                    const CalibrateOptions& options, int points = 12);

}  // namespace eocal::calib
