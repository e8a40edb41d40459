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
  bundle.Evaluate(summary.whitened_squared, summary.residual_enu_m);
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

}  // namespace

NonlinearSummary EstimateNonlinear(const CalibrationProblem& problem,
                                   const std::vector<Eigen::Matrix3d>& covariances,
                                   const SensorConfig& config, const geo::SensorVector& seed,
                                   const NonlinearOptions& options) {
  return EstimateNonlinear(PrepareObservations(problem, covariances, options.num_threads), config, seed, options);
}

NonlinearSummary EstimateNonlinear(const std::shared_ptr<const PreparedObservations>& sightings,
                                   const SensorConfig& config, const geo::SensorVector& seed,
                                   const NonlinearOptions& options) {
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
  Bundle bundle(sightings, config, bundle_options);

  NonlinearSummary summary;
  summary.layout = config.free;
  summary.values = config.free.Scatter(config.free.Gather(seed), config.values);
  if (!bundle.failure().empty()) {
    summary.failure = bundle.failure();
    return summary;
  }
  bundle.SetValues(seed);
  const std::size_t n = sightings->size();
  auto solve = [&] {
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
  };
  solve();
  Classify(bundle, options.outlier_chi_square, summary);

  // Iterated rejection: solve on the sightings that fit, classify every
  // sighting again against the new estimate, until the set of outliers
  // stops changing. Each round's estimate comes from inliers only.
  const int k = config.free.size();
  if (options.loss != Loss::kNone && summary.usable) {
    std::vector<bool> excluded = OutlierMask(summary, n);
    for (int round = 0; round < options.outlier_rejection_rounds && !summary.outliers.empty(); ++round) {
      if ((n - summary.outliers.size()) * 3 <= static_cast<std::size_t>(k)) break;
      const geo::SensorVector before = bundle.values();
      const std::vector<double> offsets_before = bundle.offsets();
      const std::vector<bool> excluded_before = bundle.excluded();
      const std::string report_before = summary.solver_report;
      const bool converged_before = summary.converged;
      bundle.SetExcluded(excluded);
      solve();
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
  summary.values = bundle.values();
  summary.target_offsets = bundle.offsets();
  for (std::size_t a = 0; a < bundle.adjusted_targets().size(); ++a) {
    AdjustedTarget t;
    t.target = bundle.adjusted_targets()[a];
    t.shift_enu_m = Eigen::Map<const Eigen::Vector3d>(summary.target_offsets.data() + 3 * a);
    summary.adjusted_targets.push_back(t);
  }

  // Residuals, the variance factor and the Fisher information at the
  // solution, without the loss, over the sightings kept.
  summary.used.assign(n, true);
  const std::vector<bool> excluded = bundle.excluded();
  for (std::size_t i = 0; i < n; ++i) summary.used[i] = !excluded[i];
  std::vector<bool> kept = summary.used;
  for (const Outlier& o : summary.outliers) kept[o.observation] = false;
  double kept_chi_square = 0;
  std::size_t kept_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!kept[i]) continue;
    kept_chi_square += summary.whitened_squared[i];
    ++kept_count;
  }
  // A surveyed point's prior is one more observation of its three
  // parameters (no degree of freedom lost); a tie target's three are fitted
  // to its sightings alone and take three.
  std::vector<std::size_t> kept_of(sightings->frames.size(), 0);
  for (std::size_t i = 0; i < n; ++i) kept_of[sightings->target[i]] += kept[i] ? 1 : 0;
  std::size_t tie_parameters = 0;
  for (std::size_t a = 0; a < summary.adjusted_targets.size(); ++a) {
    const int target = summary.adjusted_targets[a].target;
    if (sightings->target_block[target] == TargetBlockKind::kTie) {
      tie_parameters += kept_of[target] > 0 ? Bundle::DegreesOfFreedomTaken(TargetBlockKind::kTie) : 0;
      continue;
    }
    const double sigma = sightings->target_sigma_m[target];
    kept_chi_square += summary.adjusted_targets[a].shift_enu_m.squaredNorm() / (sigma * sigma);
  }
  if (3 * kept_count > static_cast<std::size_t>(k) + tie_parameters) {
    summary.degrees_of_freedom = 3 * kept_count - k - tie_parameters;
    summary.variance_factor = kept_chi_square / summary.degrees_of_freedom;
  }
  // The Fisher information (kept sightings, no loss, no prior) and the
  // information of the solve (the sightings it used, loss and prior), from
  // one pass over the Jacobians.
  const bool covariance_wanted = summary.usable && options.compute_covariance;
  std::vector<TargetInformation> targets;
  std::vector<Bundle::InformationRequest> requests = {{&kept, false, false}};
  if (covariance_wanted) {
    requests.push_back({&summary.used, true, true, &targets});
    requests.push_back({&summary.used, true, false});  // the flight's alone: the priors' share
  }
  const std::vector<Eigen::MatrixXd> informations = bundle.Informations(requests);
  summary.information = informations[0];
  CovarianceFromInformation(summary.information, config.free, options.null_space_tolerance,
                            &summary.rank_deficient);

  if (covariance_wanted) {
    const Eigen::MatrixXd& information = informations[1];
    if (!information.allFinite()) {
      summary.failure = "the Jacobian at the solution is not finite, so no covariance";
    } else {
      summary.covariance =
          CovarianceFromInformation(information, config.free, options.null_space_tolerance);
      summary.covariance_computed = summary.covariance.allFinite();
      if (!summary.covariance_computed) summary.failure = "the covariance could not be computed";
      summary.prior_information = bundle.prior_information();
      if (summary.covariance_computed) {
        summary.prior_share =
            PriorShares(informations[2], summary.covariance, config.free, options.null_space_tolerance);
      }
      for (std::size_t a = 0; summary.covariance_computed && a < targets.size(); ++a) {
        // A tie target none of whose sightings is used is not placed: an
        // infinite covariance says so.
        summary.adjusted_targets[a].covariance_enu_m2 =
            targets[a].h_pp.isZero(0.0) ? Eigen::Matrix3d::Identity() * std::numeric_limits<double>::infinity()
                                        : TargetCovariance(targets[a], summary.covariance);
      }
    }
  }
  if (!summary.covariance_computed) summary.covariance = Eigen::MatrixXd::Zero(k, k);
  return summary;
}

}  // namespace eocal::calib
