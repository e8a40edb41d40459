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
#include "eocal/calib/pipeline/tie_targets.h"

namespace eocal::calib {
namespace {

struct TrialResult {
  geo::SensorVector linear, nonlinear, huber;
  bool linear_ok = true, nonlinear_ok = false, huber_ok = false;
  Eigen::MatrixXd huber_covariance;  // empty when not computed
  ValidationStatistics before, after_linear, after_nonlinear, after_huber;
  std::vector<geo::SensorVector> convergence;  // linear estimate at each point
};

CalibrationProblem Select(const CalibrationProblem& p, const std::vector<std::size_t>& indices,
                          std::size_t first_n) {
  CalibrationProblem out;
  out.targets = p.targets;
  out.has_motion = p.has_motion;
  for (std::size_t k = 0; k < first_n && k < indices.size(); ++k) {
    out.observations.push_back(p.observations[indices[k]]);
  }
  return out;
}

struct Study {
  const geo::Scenario& scenario;
  const SimulatedFlight& flight;
  const SensorConfig& sensor;
  bool paper_problem;
  bool has_ties;  // the scenario has tie targets
  std::vector<std::size_t> solve_set, stats_set, checkpoints;
  std::uint64_t seed;
};

TrialResult RunTrial(const Study& study, int trial) {
  std::seed_seq seq{static_cast<std::uint32_t>(study.seed), static_cast<std::uint32_t>(study.seed >> 32),
                    static_cast<std::uint32_t>(trial)};
  std::mt19937_64 rng(seq);
  const NoisyFlight noisy = AddMeasurementNoise(study.flight, study.scenario, rng);
  CalibrationProblem solve = Select(noisy.problem, study.solve_set, study.solve_set.size());
  const SensorConfig& sensor = study.sensor;

  TrialResult r;
  // The paper's estimate with the terms not estimated held, as calibrate
  // does: from the control points' sightings alone when there are tie
  // targets (their positions are not known to the calibration).
  CalibrationProblem control_only;
  if (study.has_ties) {
    control_only.targets = solve.targets;
    for (const Observation& o : solve.observations) {
      if (!solve.targets[o.target].is_tie()) control_only.observations.push_back(o);
    }
  }
  const LinearSummary linear =
      study.has_ties && control_only.observations.empty()
          ? LinearSummary{}
          : EstimateLinear(study.has_ties ? control_only : solve, std::vector<Eigen::Matrix3d>{}, {}, sensor.values);
  // (Without tie targets every trial's linear estimate counts, as it always has.)
  r.linear_ok = !study.has_ties || (linear.rank == 5 && linear.angles_rad.allFinite());
  const Vector5d linear_angles = r.linear_ok ? linear.angles_rad : Vector5d::Zero();
  r.linear = WithPaperAngles(sensor.values, linear_angles);
  const geo::SensorVector seed = r.linear_ok || !study.has_ties ? SeedFromLinear(sensor, linear_angles) : sensor.values;
  if (study.has_ties) {
    // Placed from their sightings with the seed, as calibrate places them;
    // the ones left out leave the solve.
    std::vector<std::size_t> all(solve.observations.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    std::vector<char> left_out(solve.targets.size(), 0);
    for (const TiePlacement& t : PlaceTieTargets(solve, all, seed)) {
      solve.targets[t.target].position = t.position;
      left_out[t.target] = t.left_out.empty() ? 0 : 1;
    }
    std::erase_if(solve.observations, [&](const Observation& o) { return left_out[o.target] != 0; });
  }
  const std::vector<Eigen::Matrix3d> covariances = ObservationCovariances(
      solve, study.scenario.noise, NoisePropagatedAt(sensor.values));
  NonlinearOptions options;
  options.compute_covariance = false;
  options.loss = Loss::kNone;
  const NonlinearSummary plain = EstimateNonlinear(solve, covariances, sensor, seed, options);
  r.nonlinear = plain.values;
  r.nonlinear_ok = plain.usable;
  options.loss = Loss::kHuber;
  options.compute_covariance = true;
  const NonlinearSummary huber = EstimateNonlinear(solve, covariances, sensor, seed, options);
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
        EstimateLinear(Select(solve, in_time_order, n), std::vector<Eigen::Matrix3d>{}, {}, sensor.values)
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
}

}  // namespace

MonteCarloSummary RunMonteCarlo(const geo::Scenario& scenario, const MonteCarloOptions& options) {
  const SimulatedFlight flight = FlyScenario(scenario, options.seed);
  const ParameterLayout& layout = options.sensor.free;
  const bool has_ties = std::any_of(flight.problem.targets.begin(), flight.problem.targets.end(),
                                    [](const Target& p) { return p.is_tie(); });
  Study study{scenario, flight, options.sensor, layout == ParameterLayout::PaperAngles(), has_ties,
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
  const CalibrationProblem truth_solve = Select(flight.problem, study.solve_set, study.solve_set.size());
  SensorConfig at_truth{layout, scenario.truth, {}};
  const Eigen::MatrixXd information = FisherInformation(
      truth_solve,
      ObservationCovariances(truth_solve, scenario.noise, NoisePropagatedAt(options.sensor.values)),
      at_truth);
  summary.crlb_std =
      AnalyseObservability(information, layout, scenario.truth).covariance.diagonal().cwiseSqrt();

  // The convergence curve is the paper's linear estimate over the flight so
  // far: not drawn with tie targets, which it has no place for.
  if (study.paper_problem && !study.has_ties) {
    for (int k = 1; k <= options.convergence_points; ++k) {
      const std::size_t n = study.solve_set.size() * k / options.convergence_points;
      if (n >= 3) study.checkpoints.push_back(n);
    }
  }
  summary.convergence_sightings = study.checkpoints;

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

  // Aggregate in trial order: the same figures whatever the thread count.
  const Eigen::VectorXd truth = layout.Gather(scenario.truth);
  std::vector<Eigen::VectorXd> linear, nonlinear, huber;
  int linear_failures = 0, nonlinear_failures = 0, huber_failures = 0;
  const double w = 1.0 / options.trials;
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
  return summary;
}

}  // namespace eocal::calib
