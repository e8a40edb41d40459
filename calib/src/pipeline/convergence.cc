#include "eocal/calib/pipeline/convergence.h"

#include <algorithm>
#include <cmath>

#include "eocal/calib/pipeline/flight_order.h"

namespace eocal::calib {
Convergence EstimatesAlongTheFlight(const CalibrationProblem& problem, const std::vector<std::size_t>& solve,
                                    const CalibrateOptions& options, int points) {
  Convergence c;
  const std::vector<std::size_t> ordered = InFlightOrder(problem, solve);
  const SensorConfig& sensor = options.sensor;
  const bool has_ties = HasTieTargets(problem);
  SeedOptions seed_options;
  seed_options.linear = options.linear;
  seed_options.linear_covariance = false;
  seed_options.ties = options.tie_targets;
  seed_options.num_threads = options.nonlinear.num_threads;
  NonlinearOptions nonlinear_options = options.nonlinear;
  nonlinear_options.compute_covariance = true;  // the chart's 1-sigma band
  const bool geometric = ordered.size() > kGeometricConvergenceAbove;
  for (int k = 1; k <= points; ++k) {
    const std::size_t n = geometric ? static_cast<std::size_t>(static_cast<double>(ordered.size()) *
                                                               std::pow(0.5, 0.5 * (points - k)))
                                    : ordered.size() * k / points;
    if (n < std::max<std::size_t>(6, sensor.free.size() + 1)) continue;
    const CalibrationProblem prefix = Subset(problem, ordered, n);
    ObservationSets sets;
    for (std::size_t i = 0; i < n; ++i) sets.solve.push_back(i);
    try {
      RefuseUndeterminedGeometry(prefix, sets.solve, sensor, Method::kBoth);
      const SolveInputs inputs = PrepareSolve(prefix, sets, sensor, options.noise, seed_options);
      const NonlinearSummary nonlinear =
          EstimateNonlinear(inputs.observations, sensor, inputs.seed.values, nonlinear_options);
      if (!nonlinear.usable || !nonlinear.converged || !nonlinear.covariance_computed) continue;
      const bool linear = inputs.seed.linear_computed && (!has_ties || inputs.seed.linear_sound);
      c.sightings.push_back(n);
      c.linear.push_back(linear ? WithPaperAngles(sensor.values, inputs.seed.linear.angles_rad) : nonlinear.values);
      c.nonlinear.push_back(nonlinear.values);
      c.nonlinear_std.push_back(nonlinear.covariance.diagonal().cwiseMax(0).cwiseSqrt());
    } catch (const CalibrationError&) {
      // Not determined yet: the next point has more sightings.
    }
  }
  return c;
}

}  // namespace eocal::calib
