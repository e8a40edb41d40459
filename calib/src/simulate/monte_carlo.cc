#include "eocal/calib/simulate/monte_carlo.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "eocal/calib/checks/chi_square.h"
#include "eocal/calib/simulate/fisher_information.h"
#include "eocal/calib/simulate/flight_simulation.h"
#include "eocal/calib/estimators/linear_estimator.h"
#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/checks/observability.h"
#include "eocal/calib/pipeline/solve.h"

namespace eocal::calib {
namespace {

struct TrialResult {
  geo::SensorVector linear, nonlinear, huber;
  bool linear_ok = true, nonlinear_ok = false, huber_ok = false;
  Eigen::MatrixXd huber_covariance;  // empty when not computed
  ValidationStatistics before, after_linear, after_nonlinear, after_huber;
  std::vector<geo::SensorVector> convergence;  // linear estimate at each point
};

struct Study {
  const geo::Scenario& scenario;
  const SimulatedFlight& flight;
  const SensorConfig& sensor;
  bool paper_problem;
  bool has_ties;  // the scenario has tie targets
  std::vector<std::size_t> solve_set, stats_set, checkpoints;
  std::uint64_t seed;
};

// One trial: a fresh draw of the noise, and the pipeline's stages as
// calibrate runs them (pipeline/solve.h), with no refusals and no checks;
// the estimates of the paper's linear method, of the nonlinear one without
// a loss and of the nonlinear one with Huber's (its covariance: what the
// study compares with the scatter).
TrialResult RunTrial(const Study& study, int trial) {
  std::seed_seq seq{static_cast<std::uint32_t>(study.seed), static_cast<std::uint32_t>(study.seed >> 32),
                    static_cast<std::uint32_t>(trial)};
  std::mt19937_64 rng(seq);
  const NoisyFlight noisy = AddMeasurementNoise(study.flight, study.scenario, rng);
  const CalibrationProblem solve = Subset(noisy.problem, study.solve_set, study.solve_set.size());
  const SensorConfig& sensor = study.sensor;
  ObservationSets sets;
  for (std::size_t i = 0; i < solve.observations.size(); ++i) sets.solve.push_back(i);
  SeedOptions seed_options;
  seed_options.linear_covariance = false;
  seed_options.refuse = false;
  const SolveInputs inputs = PrepareSolve(solve, sets, sensor, study.scenario.noise, seed_options);

  TrialResult r;
  // (Without tie targets every trial's linear estimate counts, as it always has.)
  r.linear_ok = !study.has_ties || inputs.seed.linear_sound;
  r.linear = WithPaperAngles(sensor.values, r.linear_ok ? inputs.seed.linear.angles_rad : Vector5d::Zero());
  NonlinearOptions options;
  options.compute_covariance = false;
  options.loss = Loss::kNone;
  const NonlinearSummary plain = EstimateNonlinear(inputs.observations, sensor, inputs.seed.values, options);
  r.nonlinear = plain.values;
  r.nonlinear_ok = plain.usable;
  options.loss = Loss::kHuber;
  options.compute_covariance = true;
  const NonlinearSummary huber = EstimateNonlinear(inputs.observations, sensor, inputs.seed.values, options);
  r.huber = huber.values;
  r.huber_ok = huber.usable;
  if (huber.covariance_computed) r.huber_covariance = huber.covariance;

  const CalibrationProblem& p = noisy.problem;
  r.before = Validate(p, study.stats_set, geo::SensorVector::Zero());
  r.after_linear = Validate(p, study.stats_set, r.linear);
  r.after_nonlinear = Validate(p, study.stats_set, r.nonlinear);
  r.after_huber = Validate(p, study.stats_set, r.huber);
  // The solve set is in time order: its first n sightings are the flight so far.
  std::vector<std::size_t> in_time_order(solve.observations.size());
  for (std::size_t i = 0; i < in_time_order.size(); ++i) in_time_order[i] = i;
  for (const std::size_t n : study.checkpoints) {
    r.convergence.push_back(WithPaperAngles(
        sensor.values,
        EstimateLinear(Subset(solve, in_time_order, n), std::vector<Eigen::Matrix3d>{}, {}, sensor.values)
            .angles_rad));
  }
  return r;
}

EstimatorStatistics Statistics(const std::vector<Eigen::VectorXd>& estimates,
                               const Eigen::VectorXd& truth, int failures) {
  EstimatorStatistics s;
  s.failures = failures;
  const Eigen::Index k = truth.size();
  s.bias = s.std = s.rmse = Eigen::VectorXd::Zero(k);
  const double n = static_cast<double>(estimates.size());
  if (estimates.empty()) return s;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(k), sq = Eigen::VectorXd::Zero(k);
  for (const auto& e : estimates) {
    mean += e / n;
    sq += (e - truth).cwiseAbs2() / n;
  }
  Eigen::VectorXd var = Eigen::VectorXd::Zero(k);
  for (const auto& e : estimates) var += (e - mean).cwiseAbs2() / std::max(1.0, n - 1);
  s.bias = mean - truth;
  s.std = var.cwiseSqrt();
  s.rmse = sq.cwiseSqrt();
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
  sum.sigma_enu_m += w * x.sigma_enu_m;
  sum.mean_enu_m += w * x.mean_enu_m;
  sum.horizontal_rms_m += w * x.horizontal_rms_m;
}

// Every trial of `study`, on the options' threads; the first exception of
// any is rethrown.
std::vector<TrialResult> RunTrials(const Study& study, const MonteCarloOptions& options) {
  std::vector<TrialResult> results(options.trials);
  std::atomic<int> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int t; (t = next++) < options.trials;) {
      try {
        results[t] = RunTrial(study, t);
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
  return results;
}

// The trials' figures, added in trial order: the same whatever the thread
// count.
void Aggregate(const Study& study, const std::vector<TrialResult>& results, MonteCarloSummary& summary) {
  const ParameterLayout& layout = summary.layout;
  const Eigen::VectorXd truth = layout.Gather(study.scenario.truth);
  std::vector<Eigen::VectorXd> linear, nonlinear, huber;
  int linear_failures = 0, nonlinear_failures = 0, huber_failures = 0;
  const double w = 1.0 / static_cast<double>(results.size());
  const double chi2_95 = layout.empty() ? 0 : ChiSquareQuantileAbove(0.05, layout.size());
  ReportedUncertainty& reported = summary.huber_reported;
  reported.mean_std = Eigen::VectorXd::Zero(layout.size());
  int with_covariance = 0;
  for (const TrialResult& r : results) {
    if (r.linear_ok) linear.push_back(layout.Gather(r.linear)); else ++linear_failures;
    if (r.nonlinear_ok) nonlinear.push_back(layout.Gather(r.nonlinear)); else ++nonlinear_failures;
    if (r.huber_ok) huber.push_back(layout.Gather(r.huber)); else ++huber_failures;
    if (r.huber_ok && r.huber_covariance.size() > 0) {
      const Eigen::VectorXd e = layout.Gather(r.huber) - truth;
      const double m2 = e.dot(r.huber_covariance.ldlt().solve(e));
      reported.mean_std += r.huber_covariance.diagonal().cwiseSqrt();
      reported.mean_mahalanobis2 += m2;
      reported.coverage_95 += m2 < chi2_95 ? 1 : 0;
      ++with_covariance;
    }
    Accumulate(r.before, w, summary.before);
    Accumulate(r.after_linear, w, summary.after_linear);
    Accumulate(r.after_nonlinear, w, summary.after_nonlinear);
    Accumulate(r.after_huber, w, summary.after_nonlinear_huber);
  }
  if (with_covariance > 0) {
    reported.mean_std /= with_covariance;
    reported.mean_mahalanobis2 /= with_covariance;
    reported.coverage_95 /= with_covariance;
  }
  summary.nonlinear_estimates = nonlinear;
  summary.huber_estimates = huber;
  if (study.paper_problem && !linear.empty()) summary.linear = Statistics(linear, truth, linear_failures);
  summary.nonlinear = Statistics(nonlinear, truth, nonlinear_failures);
  summary.nonlinear_huber = Statistics(huber, truth, huber_failures);
  for (std::size_t k = 0; k < summary.convergence_sightings.size(); ++k) {
    std::vector<Eigen::VectorXd> at;
    for (const TrialResult& r : results) at.push_back(layout.Gather(r.convergence[k]));
    summary.convergence_rmse.push_back(Statistics(at, truth, 0).rmse);
  }
}

}  // namespace

MonteCarloSummary RunMonteCarlo(const geo::Scenario& scenario, const MonteCarloOptions& options) {
  const SimulatedFlight flight = FlyScenario(scenario, options.seed);
  const ParameterLayout& layout = options.sensor.free;
  Study study{scenario, flight, options.sensor, layout == ParameterLayout::PaperAngles(), HasTieTargets(flight.problem),
              ObservationsFor(flight, false), ObservationsFor(flight, true), {}, options.seed};
  MonteCarloSummary summary;
  summary.trials = options.trials;
  summary.layout = layout;
  summary.truth = scenario.truth;
  summary.solve_sightings = study.solve_set.size();
  summary.validate_sightings = study.stats_set.size();
  summary.dropped_by_gimbal_limits = flight.dropped_by_gimbal_limits;
  if (study.stats_set.empty()) {
    study.stats_set = study.solve_set;
    summary.statistics_on_validation_routes = false;
  }

  // The bound: the noise-free solve set at the truth.
  const CalibrationProblem truth_solve = Subset(flight.problem, study.solve_set, study.solve_set.size());
  SensorConfig at_truth{layout, scenario.truth, {}};
  const Eigen::MatrixXd information =
      scenario.noise.IsCorrelated()
          ? FisherInformation(truth_solve, scenario.noise, NoisePropagatedAt(options.sensor.values), at_truth)
          : FisherInformation(truth_solve,
                              ObservationCovariances(truth_solve, scenario.noise,
                                                     NoisePropagatedAt(options.sensor.values)),
                              at_truth);
  summary.crlb_std = AnalyseObservability(information, layout, scenario.truth).covariance.diagonal().cwiseSqrt();

  // The convergence curve is the paper's linear estimate over the flight so
  // far: not drawn with tie targets, which it has no place for.
  if (study.paper_problem && !study.has_ties) {
    for (int k = 1; k <= options.convergence_points; ++k) {
      const std::size_t n = study.solve_set.size() * k / options.convergence_points;
      if (n >= 3) study.checkpoints.push_back(n);
    }
  }
  summary.convergence_sightings = study.checkpoints;
  Aggregate(study, RunTrials(study, options), summary);
  return summary;
}

}  // namespace eocal::calib
