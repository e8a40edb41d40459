#include "eocal/calib/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "eocal/calib/fisher_information.h"
#include "eocal/calib/flight_simulation.h"
#include "eocal/calib/linear_estimator.h"
#include "eocal/calib/noise_model.h"
#include "eocal/calib/observability.h"

namespace eocal::calib {
namespace {

struct TrialResult {
  geo::InstallationErrors linear, nonlinear, huber;
  bool nonlinear_ok = false, huber_ok = false;
  ValidationStatistics before, after_linear, after_nonlinear, after_huber;
  std::vector<geo::InstallationErrors> convergence;  // linear estimate at each point
};

CalibrationProblem Select(const CalibrationProblem& p, const std::vector<std::size_t>& indices,
                          std::size_t first_n) {
  CalibrationProblem out;
  out.control_points = p.control_points;
  out.lever_arm_in_body_m = p.lever_arm_in_body_m;
  for (std::size_t k = 0; k < first_n && k < indices.size(); ++k) {
    out.observations.push_back(p.observations[indices[k]]);
  }
  return out;
}

TrialResult RunTrial(const geo::Scenario& scenario, const SimulatedFlight& flight,
                     const std::vector<std::size_t>& solve_set,
                     const std::vector<std::size_t>& stats_set,
                     const std::vector<std::size_t>& checkpoints, std::uint64_t seed, int trial) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(trial)};
  std::mt19937_64 rng(seq);
  const NoisyFlight noisy = AddMeasurementNoise(flight, scenario, rng);
  const CalibrationProblem solve = Select(noisy.problem, solve_set, solve_set.size());
  const std::vector<Eigen::Matrix3d> covariances = SightingCovariances(solve, scenario.noise);

  TrialResult r;
  r.linear = EstimateLinear(solve, std::vector<Eigen::Matrix3d>{}).errors_rad;
  NonlinearOptions options;
  options.compute_covariance = false;
  options.loss = Loss::kNone;
  const NonlinearSummary plain = EstimateNonlinear(solve, covariances, r.linear, options);
  r.nonlinear = plain.errors_rad;
  r.nonlinear_ok = plain.usable;
  options.loss = Loss::kHuber;
  const NonlinearSummary huber = EstimateNonlinear(solve, covariances, r.linear, options);
  r.huber = huber.errors_rad;
  r.huber_ok = huber.usable;

  r.before = Validate(noisy.problem, stats_set, geo::InstallationErrors::Zero());
  r.after_linear = Validate(noisy.problem, stats_set, r.linear);
  r.after_nonlinear = Validate(noisy.problem, stats_set, r.nonlinear);
  r.after_huber = Validate(noisy.problem, stats_set, r.huber);
  // The solve set is in time order: its first n sightings are the flight so far.
  std::vector<std::size_t> in_time_order(solve.observations.size());
  for (std::size_t i = 0; i < in_time_order.size(); ++i) in_time_order[i] = i;
  for (const std::size_t n : checkpoints) {
    r.convergence.push_back(
        EstimateLinear(Select(solve, in_time_order, n), std::vector<Eigen::Matrix3d>{}).errors_rad);
  }
  return r;
}

EstimatorStatistics Statistics(const std::vector<geo::InstallationErrors>& estimates,
                               const geo::InstallationErrors& truth, int failures) {
  EstimatorStatistics s;
  s.failures = failures;
  const double n = static_cast<double>(estimates.size());
  if (estimates.empty()) return s;
  Vector5d mean = Vector5d::Zero(), sq = Vector5d::Zero();
  for (const auto& e : estimates) {
    mean += e / n;
    sq += (e - truth).cwiseAbs2() / n;
  }
  Vector5d var = Vector5d::Zero();
  for (const auto& e : estimates) var += (e - mean).cwiseAbs2() / std::max(1.0, n - 1);
  s.bias_rad = mean - truth;
  s.std_rad = var.cwiseSqrt();
  s.rmse_rad = sq.cwiseSqrt();
  return s;
}

void Accumulate(const ValidationStatistics& x, double w, ValidationStatistics& sum) {
  sum.n = x.n;
  sum.rms_m += w * x.rms_m;
  sum.mean_m += w * x.mean_m;
  sum.sigma.lon_deg += w * x.sigma.lon_deg;
  sum.sigma.lat_deg += w * x.sigma.lat_deg;
  sum.sigma.alt_m += w * x.sigma.alt_m;
  sum.mean.lon_deg += w * x.mean.lon_deg;
  sum.mean.lat_deg += w * x.mean.lat_deg;
  sum.mean.alt_m += w * x.mean.alt_m;
}

}  // namespace

MonteCarloSummary RunMonteCarlo(const geo::Scenario& scenario, const MonteCarloOptions& options) {
  const SimulatedFlight flight = FlyScenario(scenario, options.seed);
  const std::vector<std::size_t> solve_set = ObservationsFor(flight, false);
  std::vector<std::size_t> stats_set = ObservationsFor(flight, true);
  MonteCarloSummary summary;
  summary.trials = options.trials;
  summary.solve_sightings = solve_set.size();
  summary.validate_sightings = stats_set.size();
  summary.dropped_by_gimbal_limits = flight.dropped_by_gimbal_limits;
  if (stats_set.empty()) {
    stats_set = solve_set;
    summary.statistics_on_validation_routes = false;
  }

  // The bound: the noise-free solve set at the truth.
  const CalibrationProblem truth_solve = Select(flight.problem, solve_set, solve_set.size());
  const Matrix5d information = FisherInformation(
      truth_solve, SightingCovariances(truth_solve, scenario.noise), scenario.truth_rad);
  summary.crlb_std_rad =
      AnalyseObservability(information, scenario.truth_rad).covariance_rad2.diagonal().cwiseSqrt();

  for (int k = 1; k <= options.convergence_points; ++k) {
    const std::size_t n = solve_set.size() * k / options.convergence_points;
    if (n >= 3) summary.convergence_sightings.push_back(n);
  }

  std::vector<TrialResult> results(options.trials);
  std::atomic<int> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int t; (t = next++) < options.trials;) {
      try {
        results[t] = RunTrial(scenario, flight, solve_set, stats_set,
                              summary.convergence_sightings, options.seed, t);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      ++done;
    }
  };
  const int threads = std::max(1, options.threads > 0 ? options.threads
                                                      : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  while (options.progress && done.load() < options.trials) {
    options.progress(done.load(), options.trials);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : pool) t.join();
  if (options.progress) options.progress(options.trials, options.trials);
  if (failure) std::rethrow_exception(failure);

  // Aggregate in trial order: the same figures whatever the thread count.
  std::vector<geo::InstallationErrors> linear, nonlinear, huber;
  int nonlinear_failures = 0, huber_failures = 0;
  const double w = 1.0 / options.trials;
  for (const TrialResult& r : results) {
    linear.push_back(r.linear);
    if (r.nonlinear_ok) nonlinear.push_back(r.nonlinear); else ++nonlinear_failures;
    if (r.huber_ok) huber.push_back(r.huber); else ++huber_failures;
    Accumulate(r.before, w, summary.before);
    Accumulate(r.after_linear, w, summary.after_linear);
    Accumulate(r.after_nonlinear, w, summary.after_nonlinear);
    Accumulate(r.after_huber, w, summary.after_nonlinear_huber);
  }
  summary.linear_estimates = linear;
  summary.nonlinear_estimates = nonlinear;
  summary.huber_estimates = huber;
  summary.linear = Statistics(linear, scenario.truth_rad, 0);
  summary.nonlinear = Statistics(nonlinear, scenario.truth_rad, nonlinear_failures);
  summary.nonlinear_huber = Statistics(huber, scenario.truth_rad, huber_failures);
  for (std::size_t k = 0; k < summary.convergence_sightings.size(); ++k) {
    std::vector<geo::InstallationErrors> at;
    for (const TrialResult& r : results) at.push_back(r.convergence[k]);
    summary.convergence_rmse_rad.push_back(Statistics(at, scenario.truth_rad, 0).rmse_rad);
  }
  return summary;
}

}  // namespace eocal::calib
