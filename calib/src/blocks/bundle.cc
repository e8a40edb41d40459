#include "eocal/calib/blocks/bundle.h"

#include <ceres/normal_prior.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "parallel.h"

namespace eocal::calib {

const char* LossName(Loss loss) {
  switch (loss) {
    case Loss::kNone:
      return "none";
    case Loss::kHuber:
      return "huber";
    case Loss::kCauchy:
      return "cauchy";
  }
  return "?";
}

namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(const BundleOptions& options) {
  switch (options.loss) {
    case Loss::kNone:
      return nullptr;
    case Loss::kHuber:
      return std::make_unique<ceres::HuberLoss>(options.loss_scale);
    case Loss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(options.loss_scale);
  }
  return nullptr;
}

// Passes each iteration's number and cost to BundleOptions::on_iteration.
class IterationReporter : public ceres::IterationCallback {
 public:
  explicit IterationReporter(const std::function<void(int, double)>& report) : report_(report) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (report_) report_(summary.iteration, summary.cost);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(int, double)>& report_;
};

}  // namespace

std::shared_ptr<const WhitenedSightings> WhitenSightings(const CalibrationProblem& problem,
                                                         const std::vector<Eigen::Matrix3d>& covariances,
                                                         int threads) {
  auto w = std::make_shared<WhitenedSightings>();
  w->has_motion = problem.has_motion;
  for (const Target& p : problem.targets) {
    const geo::EnuFrame frame(p.position);
    w->frames.push_back({frame.ecef_from_enu().transpose(), frame.origin_in_ecef_m()});
    w->target_sigma_m.push_back(p.is_tie() ? 0.0 : p.sigma_m);
    w->target_is_tie.push_back(p.is_tie() ? 1 : 0);
  }
  const std::size_t n = problem.observations.size();
  w->geometry.resize(n);
  w->sqrt_information.resize(n);
  w->target.resize(n);
  std::vector<std::size_t> singular(internal::NumChunks(n), n);  // per chunk: the first singular one
  internal::ForEachChunk(n, threads, [&](std::size_t begin, std::size_t end, std::size_t t) {
    for (std::size_t i = begin; i < end; ++i) {
      const Observation& o = problem.observations[i];
      const Eigen::Matrix3d& covariance = covariances[i];
      const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
      if (llt.info() != Eigen::Success || !covariance.allFinite() ||
          !(llt.matrixL().toDenseMatrix().diagonal().array() > 0).all()) {
        singular[t] = std::min(singular[t], i);
        continue;
      }
      // W = L^-1: then W^T W = (L L^T)^-1 = S^-1.
      w->sqrt_information[i] = llt.matrixL().solve(Eigen::Matrix3d::Identity());
      const Eigen::Vector3d platform =
          geo::EcefFromGeodetic({o.sighting.lat_rad, o.sighting.lon_rad, o.sighting.height_m});
      w->geometry[i] = geo::GeometryOf(o.sighting, platform);
      w->target[i] = o.target;
    }
  });
  const std::size_t first = *std::min_element(singular.begin(), singular.end());
  if (first < n) {
    w->failure = "the noise model leaves the error covariance of the sighting on line " +
                 std::to_string(problem.observations[first].line) +
                 " singular, so it cannot be whitened (give every measurement a sigma > 0)";
  }
  return w;
}

Bundle::Bundle(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
               const SensorConfig& config, const BundleOptions& options)
    : Bundle(WhitenSightings(problem, covariances, options.num_threads), config, options) {}

Bundle::Bundle(std::shared_ptr<const WhitenedSightings> sightings, const SensorConfig& config,
               const BundleOptions& options)
    : options_(options), sightings_(std::move(sightings)), loss_(MakeLoss(options)) {
  sensor_ = SensorBlock(config.free, config.values);
  free_ = config.free.Gather(config.values);
  failure_ = sightings_->failure;
  const std::size_t n = failure_.empty() ? sightings_->size() : 0;
  excluded_.assign(n, 0);
  // The targets to adjust: surveyed with a sigma, or tie targets; sighted.
  const std::size_t targets = sightings_->frames.size();
  std::vector<std::size_t> sightings_of(targets, 0);
  for (std::size_t i = 0; i < n; ++i) ++sightings_of[sightings_->target[i]];
  adjusted_index_.assign(targets, -1);
  std::size_t adjusted_sightings = 0;
  for (std::size_t p = 0; p < targets; ++p) {
    const double sigma = p < sightings_->target_sigma_m.size() ? sightings_->target_sigma_m[p] : 0.0;
    const bool tie = p < sightings_->target_is_tie.size() && sightings_->target_is_tie[p];
    if ((sigma > 0 || tie) && sightings_of[p] > 0) {
      adjusted_index_[p] = static_cast<int>(adjusted_targets_.size());
      adjusted_targets_.push_back(static_cast<int>(p));
      adjusted_sightings += sightings_of[p];
      // The survey: offset ~ N(0, sigma^2 I), as the residual offset / sigma.
      // A tie target has none.
      offset_priors_.push_back(tie ? nullptr
                                   : std::make_unique<ceres::NormalPrior>(Eigen::Matrix3d::Identity() / sigma,
                                                                          ceres::Vector::Zero(3)));
    }
  }
  offsets_.assign(3 * adjusted_targets_.size(), 0.0);
  costs_ = MakeSightingCosts(sensor_.layout.size(), /*adjusted_target=*/false, n - adjusted_sightings);
  adjusted_costs_ = MakeSightingCosts(sensor_.layout.size(), /*adjusted_target=*/true, adjusted_sightings);
  cost_of_.resize(n);
  grouped_order_ = GroupedByAdjustedTarget(n);
  for (const std::size_t i : grouped_order_) {
    const int p = sightings_->target[i];
    const SightingResidual residual(&sightings_->geometry[i], &sightings_->frames[p],
                                    &sightings_->sqrt_information[i], &sensor_);
    SightingCosts& store = adjusted_index_[p] < 0 ? *costs_ : *adjusted_costs_;
    store.Add(residual, &excluded_, i);
    cost_of_[i] = &store[store.size() - 1];
  }
  // The priors on the terms: the user's (config.prior, on the terms it
  // covers), and the default on every other free term. One NormalPrior,
  // residual A (x - b), with A^T A their information.
  const int k = sensor_.layout.size();
  const TermPrior user = config.prior.On(sensor_.layout);
  prior_information_ = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(k);
  std::vector<bool> covered(k, false);
  if (!user.empty()) {
    const int m = static_cast<int>(user.terms.size());
    std::vector<int> at(m);
    for (int a = 0; a < m; ++a) at[a] = sensor_.layout.IndexOf(user.terms[a]);
    const Eigen::MatrixXd information = user.covariance.inverse();
    for (int a = 0; a < m; ++a) {
      covered[at[a]] = true;
      mean[at[a]] = user.mean[a];
      for (int b = 0; b < m; ++b) prior_information_(at[a], at[b]) = information(a, b);
    }
  }
  if (options_.default_prior_sizes > 0) {
    const Eigen::VectorXd sigma = options_.default_prior_sizes * sensor_.layout.TypicalSizes();
    for (int i = 0; i < k; ++i) {
      if (!covered[i]) prior_information_(i, i) = 1.0 / (sigma[i] * sigma[i]);
    }
  }
  if (k > 0 && !prior_information_.isZero(0)) {
    // A = U with U^T U = the information (upper Cholesky factor); rows of
    // the terms without any prior are zero.
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(prior_information_);
    const Eigen::MatrixXd a =
        (ldlt.transpositionsP().transpose() * Eigen::MatrixXd(ldlt.matrixL()) *
         ldlt.vectorD().cwiseMax(0.0).cwiseSqrt().asDiagonal())
            .transpose();
    prior_ = std::make_unique<ceres::NormalPrior>(a, mean);
  }
}

Bundle::~Bundle() = default;

std::vector<std::size_t> Bundle::GroupedByAdjustedTarget(std::size_t n) const {
  // A counting sort by adjusted target (the sightings of fixed targets last),
  // stable: each target's sightings keep their order.
  const std::size_t adjusted = adjusted_targets_.size();
  std::vector<std::size_t> start(adjusted + 2, 0);
  auto bucket = [&](std::size_t i) {
    const int a = adjusted_index_[sightings_->target[i]];
    return a < 0 ? adjusted : static_cast<std::size_t>(a);
  };
  for (std::size_t i = 0; i < n; ++i) ++start[bucket(i) + 1];
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[start[bucket(i)]++] = i;
  return order;
}

geo::SensorVector Bundle::values() const { return sensor_.layout.Scatter(free_, sensor_.held); }

void Bundle::SetValues(const geo::SensorVector& values) {
  free_ = sensor_.layout.Gather(values);  // same size: the block's address is unchanged
}

void Bundle::SetOffsets(const std::vector<double>& offsets) {
  std::copy(offsets.begin(), offsets.begin() + static_cast<std::ptrdiff_t>(offsets_.size()), offsets_.begin());
}

void Bundle::ParametersOf(std::size_t i, const double* parameters[2]) const {
  parameters[0] = free_.data();
  const int a = adjusted_index_[sightings_->target[i]];
  parameters[1] = a < 0 ? nullptr : offsets_.data() + 3 * a;
}

void Bundle::SetExcluded(const std::vector<bool>& excluded) {
  for (std::size_t i = 0; i < excluded_.size(); ++i) excluded_[i] = excluded[i] ? 1 : 0;
}

void Bundle::BuildCeresProblem() {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres_problem_ = std::make_unique<ceres::Problem>(problem_options);
  ceres_problem_->AddParameterBlock(free_.data(), static_cast<int>(free_.size()));
  for (std::size_t a = 0; a < adjusted_targets_.size(); ++a) {
    ceres_problem_->AddParameterBlock(offsets_.data() + 3 * a, 3);
    if (offset_priors_[a]) {
      ceres_problem_->AddResidualBlock(offset_priors_[a].get(), nullptr, offsets_.data() + 3 * a);
    }
  }
  for (const std::size_t i : grouped_order_) {
    const double* parameters[2];
    ParametersOf(i, parameters);
    auto* cost = const_cast<SightingCost*>(cost_of_[i]);  // Ceres evaluates it; it is not changed
    if (parameters[1] == nullptr) {
      ceres_problem_->AddResidualBlock(cost, loss_.get(), free_.data());
    } else {
      ceres_problem_->AddResidualBlock(cost, loss_.get(), free_.data(), const_cast<double*>(parameters[1]));
    }
  }
  if (prior_) ceres_problem_->AddResidualBlock(prior_.get(), nullptr, free_.data());
}

BundleSolveReport Bundle::Solve() {
  BundleSolveReport report;
  if (!failure_.empty()) return report;
  if (!ceres_problem_) BuildCeresProblem();
  // A tie target with every sighting excluded has no residual left to place
  // it: it is held where it is until a sighting comes back.
  std::vector<std::size_t> used_sightings(adjusted_targets_.size(), 0);
  for (std::size_t i = 0; i < cost_of_.size(); ++i) {
    const int a = adjusted_index_[sightings_->target[i]];
    if (a >= 0 && !excluded_[i]) ++used_sightings[a];
  }
  for (std::size_t a = 0; a < adjusted_targets_.size(); ++a) {
    double* block = offsets_.data() + 3 * a;
    const bool held = !offset_priors_[a] && used_sightings[a] == 0;
    if (held && !ceres_problem_->IsParameterBlockConstant(block)) ceres_problem_->SetParameterBlockConstant(block);
    if (!held && ceres_problem_->IsParameterBlockConstant(block)) ceres_problem_->SetParameterBlockVariable(block);
  }
  ceres::Solver::Options solver_options;
  // One block of at most kNumTerms parameters: its normal equations are
  // small, and Ceres' Jacobi scaling evens out the terms' units.
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  if (!adjusted_targets_.empty()) {
    // The targets' 3x3 blocks are eliminated first (each touches the terms
    // alone), leaving a dense K x K reduced system: DENSE_SCHUR.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (std::size_t a = 0; a < adjusted_targets_.size(); ++a) ordering->AddElementToGroup(offsets_.data() + 3 * a, 0);
    ordering->AddElementToGroup(free_.data(), 1);
    solver_options.linear_solver_type = ceres::DENSE_SCHUR;
    solver_options.linear_solver_ordering = ordering;
  }
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.num_threads = options_.num_threads;
  // Ceres' Schur eliminator adds the points' contributions to the reduced
  // system from several threads (one per point's rows) in whatever order
  // they finish: with two points or more the same run twice would differ in
  // the last bits. One thread then keeps every result a function of the
  // inputs alone (eocal's own passes stay threaded); with one point there is
  // one writer, and Ceres keeps its threads.
  if (adjusted_targets_.size() > 1) solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.gradient_tolerance = options_.gradient_tolerance;
  solver_options.parameter_tolerance = options_.parameter_tolerance;
  solver_options.initial_trust_region_radius = options_.initial_trust_region_radius;
  IterationReporter reporter(options_.on_iteration);
  if (options_.on_iteration) solver_options.callbacks.push_back(&reporter);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, ceres_problem_.get(), &summary);
  report.brief_report = summary.BriefReport();
  report.iterations = static_cast<int>(summary.iterations.size());
  report.usable = summary.IsSolutionUsable() && free_.allFinite() && std::isfinite(summary.final_cost);
  report.converged = report.usable && summary.termination_type == ceres::CONVERGENCE;
  return report;
}

void Bundle::Evaluate(std::vector<double>& whitened_squared, std::vector<Eigen::Vector3d>& enu_m) const {
  const std::size_t n = num_observations();
  whitened_squared.resize(n);
  enu_m.resize(n);
  internal::ForEachChunk(n, options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      Eigen::Vector3d r;
      const double* parameters[2];
      ParametersOf(i, parameters);
      CostOf(i).EvaluateAlways(parameters, r.data(), nullptr);
      whitened_squared[i] = r.squaredNorm();
      // r = W e, W lower triangular.
      enu_m[i] = sightings_->sqrt_information[i].triangularView<Eigen::Lower>().solve(r);
    }
  });
}

void Bundle::NormalEquations(const std::vector<bool>& use, Eigen::MatrixXd& information,
                             Eigen::VectorXd& gradient) const {
  std::vector<Eigen::MatrixXd> informations;
  std::vector<Eigen::VectorXd> gradients;
  std::vector<std::vector<TargetInformation>> targets;
  Pass({{&use, false, true}}, informations, gradients, targets);
  information = std::move(informations[0]);
  gradient = std::move(gradients[0]);
}

Eigen::MatrixXd Bundle::Information(const std::vector<bool>& use, bool with_loss, bool with_prior) const {
  return Informations({{&use, with_loss, with_prior}}).front();
}

std::vector<Eigen::MatrixXd> Bundle::Informations(const std::vector<InformationRequest>& requests) const {
  std::vector<PassRequest> pass;
  for (const InformationRequest& q : requests) pass.push_back({q.use, q.with_loss, false});
  std::vector<Eigen::MatrixXd> informations;
  std::vector<Eigen::VectorXd> gradients;
  std::vector<std::vector<TargetInformation>> targets;
  Pass(pass, informations, gradients, targets);
  for (std::size_t q = 0; q < requests.size(); ++q) {
    if (requests[q].with_prior && prior_) informations[q] += prior_information_;
    if (requests[q].targets != nullptr) *requests[q].targets = std::move(targets[q]);
  }
  return informations;
}

namespace {

// One adjusted target's share of a pass: sum over its sightings of
// w W^T W (its information), w J_p^T J_s = -w W^T J_s, and -w W^T r.
struct TargetSums {
  Eigen::Matrix3d h_pp = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd h_ps;
  Eigen::Vector3d g_p = Eigen::Vector3d::Zero();
};

// A chunk's sums over the sensor terms, and per adjusted target touched
// (the targets in the order first met: deterministic for a chunk). A
// chunk's sightings are mostly of a few targets in runs (a tracker holds
// one target, then the next), so the last one is remembered and a short
// list searched; past 16 targets (sightings of many tie targets
// interleaved) a hash map finds the slot.
struct ChunkSums {
  Eigen::MatrixXd h_ss;
  Eigen::VectorXd g_s;
  std::vector<int> targets;
  std::vector<TargetSums> target_sums;
  std::unordered_map<int, int> slot_of;  // filled from the 17th target on
  int last = -1, last_slot = -1;
  TargetSums& Of(int a, int k) {
    if (a != last) {
      last_slot = -1;
      if (slot_of.empty()) {
        const auto it = std::find(targets.begin(), targets.end(), a);
        if (it != targets.end()) last_slot = static_cast<int>(it - targets.begin());
      } else if (const auto it = slot_of.find(a); it != slot_of.end()) {
        last_slot = it->second;
      }
      if (last_slot < 0) {
        last_slot = static_cast<int>(targets.size());
        targets.push_back(a);
        target_sums.emplace_back().h_ps = Eigen::MatrixXd::Zero(3, k);
        if (targets.size() == 17) {
          for (int s = 0; s < 17; ++s) slot_of.emplace(targets[s], s);
        } else if (targets.size() > 17) {
          slot_of.emplace(a, last_slot);
        }
      }
      last = a;
    }
    return target_sums[last_slot];
  }
};

}  // namespace

void Bundle::Pass(const std::vector<PassRequest>& requests, std::vector<Eigen::MatrixXd>& informations,
                  std::vector<Eigen::VectorXd>& gradients,
                  std::vector<std::vector<TargetInformation>>& targets) const {
  const int k = sensor_.layout.size();
  const std::size_t m = requests.size();
  const std::size_t chunks = internal::NumChunks(num_observations());
  std::vector<ChunkSums> partial(chunks * m);  // partial[t * m + q]
  for (ChunkSums& c : partial) {
    c.h_ss = Eigen::MatrixXd::Zero(k, k);
    c.g_s = Eigen::VectorXd::Zero(k);
  }
  internal::ForEachChunk(num_observations(), options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t t) {
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, geo::kNumTerms> j(3, k);
    Eigen::Vector3d r;
    double* jacobians[] = {j.data(), nullptr};
    for (std::size_t i = begin; i < end; ++i) {
      bool wanted = false;
      for (const PassRequest& q : requests) wanted |= (*q.use)[i];
      if (!wanted) continue;
      const double* parameters[2];
      ParametersOf(i, parameters);
      CostOf(i).EvaluateAlways(parameters, r.data(), jacobians);
      double rho[3] = {1, 0, 0};
      if (loss_) loss_->Evaluate(r.squaredNorm(), rho);
      const int a = adjusted_index_[sightings_->target[i]];
      for (std::size_t q = 0; q < m; ++q) {
        if (!(*requests[q].use)[i]) continue;
        const double w = requests[q].with_loss && loss_ ? rho[1] : 1.0;
        ChunkSums& c = partial[t * m + q];
        // J^T J of a 3-row Jacobian, upper triangle: cheaper written out
        // than a general dynamic-size product.
        for (int x = 0; x < k; ++x) {
          for (int y = x; y < k; ++y) {
            c.h_ss(x, y) += w * (j(0, x) * j(0, y) + j(1, x) * j(1, y) + j(2, x) * j(2, y));
          }
        }
        if (requests[q].want_gradient) c.g_s.noalias() += w * (j.transpose() * r);
        if (a >= 0) {
          const Eigen::Matrix3d& sqrt_information = sightings_->sqrt_information[i];
          TargetSums& ts = c.Of(a, k);
          ts.h_pp.noalias() += w * (sqrt_information.transpose() * sqrt_information);
          ts.h_ps.noalias() -= w * (sqrt_information.transpose() * j);
          if (requests[q].want_gradient) ts.g_p.noalias() -= w * (sqrt_information.transpose() * r);
        }
      }
    }
  });
  const std::size_t num_adjusted = adjusted_targets_.size();
  informations.assign(m, Eigen::MatrixXd::Zero(k, k));
  gradients.assign(m, Eigen::VectorXd::Zero(k));
  targets.assign(m, {});
  for (std::size_t q = 0; q < m; ++q) {
    std::vector<TargetSums> sums(num_adjusted);
    for (TargetSums& ts : sums) ts.h_ps = Eigen::MatrixXd::Zero(3, k);
    Eigen::MatrixXd& h = informations[q];
    Eigen::VectorXd& g = gradients[q];
    for (std::size_t t = 0; t < chunks; ++t) {  // in chunk order: the same for any thread count
      const ChunkSums& c = partial[t * m + q];
      h += c.h_ss;
      g += c.g_s;
      for (std::size_t s = 0; s < c.targets.size(); ++s) {
        TargetSums& ts = sums[c.targets[s]];
        ts.h_pp += c.target_sums[s].h_pp;
        ts.h_ps += c.target_sums[s].h_ps;
        ts.g_p += c.target_sums[s].g_p;
      }
    }
    h.triangularView<Eigen::StrictlyLower>() = h.transpose();
    // Eliminate each target: its survey prior (offset / sigma) joins its
    // block, then S = H_ss - H_ps^T H_pp^-1 H_ps, g = g_s - H_ps^T H_pp^-1 g_p.
    targets[q].resize(num_adjusted);
    for (std::size_t a = 0; a < num_adjusted; ++a) {
      TargetSums& ts = sums[a];
      if (offset_priors_[a]) {
        const double sigma = sightings_->target_sigma_m[adjusted_targets_[a]];
        ts.h_pp.diagonal().array() += 1.0 / (sigma * sigma);
        if (requests[q].want_gradient) {
          ts.g_p += Eigen::Map<const Eigen::Vector3d>(offsets_.data() + 3 * a) / (sigma * sigma);
        }
      } else if (ts.h_pp.isZero(0.0)) {
        continue;  // a tie target none of whose sightings is used
      }
      const Eigen::LLT<Eigen::Matrix3d> llt(ts.h_pp);
      const Eigen::MatrixXd solved = llt.solve(ts.h_ps);  // H_pp^-1 H_ps
      h.noalias() -= ts.h_ps.transpose() * solved;
      if (requests[q].want_gradient) g.noalias() -= solved.transpose() * ts.g_p;
      targets[q][a].h_pp = ts.h_pp;
      targets[q][a].h_ps = std::move(ts.h_ps);
    }
    h = 0.5 * (h + h.transpose());
  }
}

Eigen::Matrix3d TargetCovariance(const TargetInformation& target, const Eigen::MatrixXd& terms_covariance) {
  const Eigen::Matrix3d h_pp_inverse = target.h_pp.inverse();
  const Eigen::MatrixXd b = h_pp_inverse * target.h_ps;  // 3 x K
  Eigen::Matrix3d c = h_pp_inverse + b * terms_covariance * b.transpose();
  return 0.5 * (c + c.transpose());
}

}  // namespace eocal::calib
