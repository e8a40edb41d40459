// `eocal montecarlo`: many noisy flights of one scenario, each estimator
// against the truth and the Cramer-Rao bound (the paper's section 3.1).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "eocal/calib/estimators/nonlinear_estimator.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/calib/checks/validation.h"
#include "eocal/geo/scenario.h"

namespace eocal::calib {

struct MonteCarloOptions {
  int trials = 100;
  /// Draws the flight's attitude (once) and, with the trial's index, each
  /// trial's noise: results do not depend on the number of threads.
  std::uint64_t seed = 1;
  /// Worker threads; 0 = one per core.
  int threads = 0;
  /// What each trial estimates and holds, as `calibrate --estimate` and
  /// `--model` say (default: the paper's five angles, everything else 0).
  SensorConfig sensor;
  /// Points of the convergence curve (the linear estimate as sightings are
  /// added in time order, the paper's figures 7 and 11; only when the five
  /// angles are what is estimated).
  int convergence_points = 10;
  /// Called from the calling thread with (trials done, trials) while it waits.
  std::function<void(int, int)> progress;
};

/// Bias, scatter and RMSE of one estimator over the trials, per free term
/// (internal units, MonteCarloSummary::layout order).
struct EstimatorStatistics {
  Eigen::VectorXd bias, std, rmse;
  int failures = 0;  ///< trials whose solve failed (not in the figures)
};

/// Whether the uncertainty an estimator reports is the spread it has.
struct ReportedUncertainty {
  Eigen::VectorXd mean_std;  ///< the reported 1-sigma, averaged over the trials
  /// Mean of (estimate - truth)^T C^-1 (estimate - truth) with C the
  /// reported covariance: the number of free terms when C is honest.
  double mean_mahalanobis2 = 0;
  /// Fraction of trials whose estimate lies in its reported 95 % region
  /// (Mahalanobis^2 below the chi-square 95 % point): 0.95 when honest.
  double coverage_95 = 0;
};

struct MonteCarloSummary {
  int trials = 0;
  ParameterLayout layout;  ///< the estimated terms, the order of every vector here
  geo::SensorVector truth = geo::SensorVector::Zero();
  std::size_t solve_sightings = 0, validate_sightings = 0, dropped_by_gimbal_limits = 0;
  /// sqrt of the Cramer-Rao bound's diagonal for the solve set's geometry and noise.
  Eigen::VectorXd crlb_std;
  /// The paper's linear estimator, when the five angles are what is estimated.
  std::optional<EstimatorStatistics> linear;
  EstimatorStatistics nonlinear, nonlinear_huber;
  /// The Huber estimate's reported covariance against its spread.
  ReportedUncertainty huber_reported;
  /// Tables 2/6 on the validation routes (the solve routes when there are
  /// none), each figure averaged over the trials.
  ValidationStatistics before, after_linear, after_nonlinear, after_nonlinear_huber;
  bool statistics_on_validation_routes = true;
  /// Every trial's estimates of the free terms, in trial order (for the
  /// report's histograms).
  std::vector<Eigen::VectorXd> nonlinear_estimates, huber_estimates;
  /// Convergence: solve sightings used, and the linear estimate's RMSE there
  /// (empty unless the five angles are what is estimated).
  std::vector<std::size_t> convergence_sightings;
  std::vector<Eigen::VectorXd> convergence_rmse;
};

MonteCarloSummary RunMonteCarlo(const geo::Scenario& scenario, const MonteCarloOptions& options);

}  // namespace eocal::calib
