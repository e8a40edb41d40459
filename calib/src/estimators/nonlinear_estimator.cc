#include "eocal/calib/estimators/nonlinear_estimator.h"

#include "eocal/calib/blocks/scaled_inverse.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eocal::calib {

Eigen::MatrixXd CovarianceFromInformation(const Eigen::MatrixXd& information,
                                          const ParameterLayout& layout,
                                          double null_space_tolerance, bool* rank_deficient) {
  const ScaledInverse inverse = InvertScaled(information, layout.TypicalSizes(), null_space_tolerance);
  if (rank_deficient != nullptr) *rank_deficient = inverse.deficient;
  return 0.5 * (inverse.inverse + inverse.inverse.transpose());  // symmetric to the last bit
}

Eigen::VectorXd PriorShares(const Eigen::MatrixXd& data_information, const Eigen::MatrixXd& covariance,
                            const ParameterLayout& layout, double null_space_tolerance) {
  const int k = layout.size();
  const Eigen::VectorXd d = layout.TypicalSizes();
  const ScaledInverse data = InvertScaled(data_information, d, null_space_tolerance);
  Eigen::VectorXd null_component = Eigen::VectorXd::Zero(k), data_variance = Eigen::VectorXd::Zero(k);
  for (int j = 0; j < k; ++j) {
    const Eigen::VectorXd v = data.eigenvectors.col(j);
    if (data.Kept(j)) {
      data_variance += (v.cwiseAbs2() / data.eigenvalues[j]).cwiseProduct(d.cwiseAbs2());
    } else {
      null_component += v.cwiseAbs2();
    }
  }
  Eigen::VectorXd share(k);
  for (int i = 0; i < k; ++i) {
    share[i] = null_component[i] > 1e-6 || data_variance[i] <= 0
                   ? 1.0
                   : std::clamp(1.0 - covariance(i, i) / data_variance[i], 0.0, 1.0);
  }
  return share;
}

namespace {

// Every observation's residual and chi-square at the bundle's current
// values, and the outliers among them.
void Classify(const Bundle& bundle, double outlier_chi_square, NonlinearSummary& summary) {
  bundle.Evaluate(summary.whitened_squared, summary.residual_enu_m, &summary.decorrelated);
  summary.outliers.clear();
  for (std::size_t i = 0; i < summary.whitened_squared.size(); ++i) {
    if (summary.whitened_squared[i] > outlier_chi_square) {
      summary.outliers.push_back({i, summary.whitened_squared[i], summary.residual_enu_m[i].norm()});
    }
  }
}

std::vector<bool> OutlierMask(const NonlinearSummary& summary, std::size_t n) {
  std::vector<bool> mask(n, false);
  for (const Outlier& o : summary.outliers) mask[o.observation] = true;
  return mask;
}

BundleOptions BundleOptionsOf(const NonlinearOptions& options) {
  BundleOptions bundle_options;
  bundle_options.loss = options.loss;
  bundle_options.loss_scale = options.loss_scale;
  bundle_options.default_prior_sizes = options.default_prior_sizes;
  bundle_options.max_iterations = options.max_iterations;
  bundle_options.num_threads = options.num_threads;
  bundle_options.function_tolerance = options.function_tolerance;
  bundle_options.gradient_tolerance = options.gradient_tolerance;
  bundle_options.parameter_tolerance = options.parameter_tolerance;
  bundle_options.on_iteration = options.on_iteration;
  return bundle_options;
}

// One Levenberg-Marquardt solve of the bundle, into the summary.
void SolveOnce(Bundle& bundle, const NonlinearOptions& options, NonlinearSummary& summary) {
  if (options.max_iterations <= 0) {
    summary.usable = bundle.values().allFinite();
    summary.converged = false;
    return;
  }
  const BundleSolveReport report = bundle.Solve();
  summary.solver_report = report.brief_report;
  summary.iterations += report.iterations;
  summary.usable = report.usable;
  summary.converged = report.converged;
  if (!summary.usable) summary.failure = "Ceres found no usable solution: " + report.brief_report;
}

// Iterated rejection: solve on the observations that fit, classify every
// observation again against the new estimate, until the set of outliers
// stops changing. Each round's estimate comes from inliers only; a round
// whose solve fails is undone (its state evaluated again) and ends them.
void RejectOutliers(Bundle& bundle, const NonlinearOptions& options, NonlinearSummary& summary) {
  const std::size_t n = bundle.num_observations();
  const std::size_t k = static_cast<std::size_t>(bundle.layout().size());
  std::vector<bool> excluded = OutlierMask(summary, n);
  for (int round = 0; round < options.outlier_rejection_rounds && !summary.outliers.empty(); ++round) {
    if ((n - summary.outliers.size()) * 3 <= k) break;
    const geo::SensorVector before = bundle.values();
    const std::vector<double> offsets_before = bundle.offsets();
    const std::vector<bool> excluded_before = bundle.excluded();
    const std::string report_before = summary.solver_report;
    const bool converged_before = summary.converged;
    bundle.SetExcluded(excluded);
    if (options.on_stage) options.on_stage("outlier rejection round " + std::to_string(round + 1));
    SolveOnce(bundle, options, summary);
    ++summary.rejection_rounds;
    if (!summary.usable) {  // keep the last usable round: its state, evaluated again
      bundle.SetExcluded(excluded_before);
      bundle.SetValues(before);
      bundle.SetOffsets(offsets_before);
      summary.usable = true;
      summary.converged = converged_before;
      summary.solver_report = report_before;
      summary.failure.clear();
      Classify(bundle, options.outlier_chi_square, summary);
      break;
    }
    Classify(bundle, options.outlier_chi_square, summary);
    std::vector<bool> next = OutlierMask(summary, n);
    if (next == excluded) break;
    excluded = std::move(next);
  }
}

// The kept observations' chi-square over their degrees of freedom: each
// observation's rows (its kind's), less the free terms and the parameters
// each target block takes (Bundle::DegreesOfFreedomTaken), with a surveyed
// point's prior residual |shift / sigma|^2 counted (one more observation of
// its three coordinates).
void VarianceFactor(const PreparedObservations& observations, const std::vector<bool>& kept, int k,
                    NonlinearSummary& summary) {
  double chi_square = 0;
  std::size_t rows = 0;
  std::vector<std::size_t> kept_of(observations.frames.size(), 0);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (!kept[i]) continue;
    chi_square += summary.whitened_squared[i];
    rows += static_cast<std::size_t>(RowsOf(observations.kind[i]));
    ++kept_of[observations.target[i]];
  }
  std::size_t taken = 0;
  for (const AdjustedTarget& a : summary.adjusted_targets) {
    const TargetBlockKind kind = observations.target_block[a.target];
    if (kind == TargetBlockKind::kTie) {
      taken += kept_of[a.target] > 0 ? static_cast<std::size_t>(Bundle::DegreesOfFreedomTaken(kind)) : 0;
      continue;
    }
    const double sigma = observations.target_sigma_m[a.target];
    chi_square += a.shift_enu_m.squaredNorm() / (sigma * sigma);
  }
  if (rows > static_cast<std::size_t>(k) + taken) {
    summary.degrees_of_freedom = rows - k - taken;
    summary.variance_factor = chi_square / summary.degrees_of_freedom;
  }
}

// The Fisher information (kept observations, no loss, no prior) and, when
// asked, the covariance from the information of the solve (the
// observations it used, loss and prior), the prior shares and the adjusted
// targets' covariances, from one pass over the Jacobians.
void Informations(const Bundle& bundle, const std::vector<bool>& kept, const NonlinearOptions& options,
                  NonlinearSummary& summary) {
  const ParameterLayout& free = bundle.layout();
  const bool covariance_wanted = summary.usable && options.compute_covariance;
  if (options.on_stage) options.on_stage(covariance_wanted ? "covariance" : "information");
  std::vector<TargetInformation> targets;
  std::vector<Bundle::InformationRequest> requests = {{&kept, false, false}};
  if (covariance_wanted) {
    requests.push_back({&summary.used, true, true, &targets});
    requests.push_back({&summary.used, true, false});  // the flight's alone: the priors' share
  }
  const std::vector<Eigen::MatrixXd> informations = bundle.Informations(requests);
  summary.information = informations[0];
  CovarianceFromInformation(summary.information, free, options.null_space_tolerance, &summary.rank_deficient);
  if (!covariance_wanted) return;
  if (!informations[1].allFinite()) {
    summary.failure = "the Jacobian at the solution is not finite, so no covariance";
    return;
  }
  summary.covariance = CovarianceFromInformation(informations[1], free, options.null_space_tolerance);
  summary.covariance_computed = summary.covariance.allFinite();
  if (!summary.covariance_computed) summary.failure = "the covariance could not be computed";
  summary.prior_information = bundle.prior_information();
  if (!summary.covariance_computed) return;
  summary.prior_share = PriorShares(informations[2], summary.covariance, free, options.null_space_tolerance);
  for (std::size_t a = 0; a < targets.size(); ++a) {
    // A tie target none of whose observations is used is not placed: an
    // infinite covariance says so.
    summary.adjusted_targets[a].covariance_enu_m2 =
        targets[a].h_pp.isZero(0.0) ? Eigen::Matrix3d::Identity() * std::numeric_limits<double>::infinity()
                                    : TargetCovariance(targets[a], summary.covariance);
  }
}

}  // namespace

NonlinearSummary EstimateNonlinear(const CalibrationProblem& problem,
                                   const std::vector<Eigen::Matrix3d>& covariances,
                                   const SensorConfig& config, const geo::SensorVector& seed,
                                   const NonlinearOptions& options) {
  return EstimateNonlinear(PrepareObservations(problem, covariances, options.num_threads), config, seed, options);
}

NonlinearSummary EstimateNonlinear(const std::shared_ptr<const PreparedObservations>& observations,
                                   const SensorConfig& config, const geo::SensorVector& seed,
                                   const NonlinearOptions& options) {
  Bundle bundle(observations, config, BundleOptionsOf(options));
  NonlinearSummary summary;
  summary.layout = config.free;
  summary.values = config.free.Scatter(config.free.Gather(seed), config.values);
  if (!bundle.failure().empty()) {
    summary.failure = bundle.failure();
    return summary;
  }
  bundle.SetValues(seed);
  if (options.on_stage) options.on_stage("solve");
  SolveOnce(bundle, options, summary);
  Classify(bundle, options.outlier_chi_square, summary);
  if (options.loss != Loss::kNone && summary.usable) RejectOutliers(bundle, options, summary);
  summary.values = bundle.values();
  summary.target_offsets = bundle.offsets();
  for (std::size_t a = 0; a < bundle.adjusted_targets().size(); ++a) {
    AdjustedTarget t;
    t.target = bundle.adjusted_targets()[a];
    t.shift_enu_m = Eigen::Map<const Eigen::Vector3d>(summary.target_offsets.data() + 3 * a);
    summary.adjusted_targets.push_back(t);
  }
  // Residuals, the variance factor and the Fisher information at the
  // solution, without the loss, over the observations kept.
  const std::size_t n = observations->size();
  const std::vector<bool> excluded = bundle.excluded();
  summary.used.assign(n, true);
  for (std::size_t i = 0; i < n; ++i) summary.used[i] = !excluded[i];
  std::vector<bool> kept = summary.used;
  for (const Outlier& o : summary.outliers) kept[o.observation] = false;
  VarianceFactor(*observations, kept, config.free.size(), summary);
  Informations(bundle, kept, options, summary);
  if (!summary.covariance_computed) summary.covariance = Eigen::MatrixXd::Zero(config.free.size(), config.free.size());
  return summary;
}

}  // namespace eocal::calib
