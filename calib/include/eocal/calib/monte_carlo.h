// `eocal montecarlo`: many noisy flights of one scenario, each estimator
// against the truth and the Cramer-Rao bound (the paper's section 3.1).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "eocal/calib/nonlinear_estimator.h"
#include "eocal/calib/validation.h"
#include "eocal/geo/scenario.h"

namespace eocal::calib {

struct MonteCarloOptions {
  int trials = 100;
  /// Draws the flight's attitude (once) and, with the trial's index, each
  /// trial's noise: results do not depend on the number of threads.
  std::uint64_t seed = 1;
  /// Worker threads; 0 = one per core.
  int threads = 0;
  /// Points of the convergence curve (the linear estimate as sightings are
  /// added in time order, the paper's figures 7 and 11).
  int convergence_points = 10;
  /// Called from the calling thread with (trials done, trials) while it waits.
  std::function<void(int, int)> progress;
};

/// Bias, scatter and RMSE of one estimator over the trials (radians).
struct EstimatorStatistics {
  Vector5d bias_rad = Vector5d::Zero();
  Vector5d std_rad = Vector5d::Zero();   ///< sample standard deviation
  Vector5d rmse_rad = Vector5d::Zero();  ///< root-mean-square error against the truth
  int failures = 0;                      ///< trials whose solve failed (not in the figures)
};

struct MonteCarloSummary {
  int trials = 0;
  std::size_t solve_sightings = 0, validate_sightings = 0, dropped_by_gimbal_limits = 0;
  /// sqrt of the Cramer-Rao bound's diagonal for the solve set's geometry and noise.
  Vector5d crlb_std_rad = Vector5d::Zero();
  EstimatorStatistics linear, nonlinear, nonlinear_huber;
  /// Tables 2/6 on the validation routes (the solve routes when there are
  /// none), each figure averaged over the trials.
  ValidationStatistics before, after_linear, after_nonlinear, after_nonlinear_huber;
  bool statistics_on_validation_routes = true;
  /// Every trial's estimates, in trial order (for the report's histograms).
  std::vector<geo::InstallationErrors> linear_estimates, nonlinear_estimates, huber_estimates;
  /// Convergence: solve sightings used, and the linear estimate's RMSE there.
  std::vector<std::size_t> convergence_sightings;
  std::vector<Vector5d> convergence_rmse_rad;
};

MonteCarloSummary RunMonteCarlo(const geo::Scenario& scenario, const MonteCarloOptions& options);

}  // namespace eocal::calib
