#include "eocal/calib/blocks/bundle.h"

#include <ceres/normal_prior.h>
#include <ceres/solver.h>

#include <algorithm>
#include <cmath>

#include "eocal/calib/residuals/observation_kinds.h"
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

constexpr int kNumKinds = static_cast<int>(ObservationKind::kCount);

}  // namespace

Bundle::Bundle(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
               const SensorConfig& config, const BundleOptions& options)
    : Bundle(PrepareObservations(problem, covariances, options.num_threads), config, options) {}

Bundle::Bundle(std::shared_ptr<const PreparedObservations> observations, const SensorConfig& config,
               const BundleOptions& options)
    : options_(options),
      observations_(std::move(observations)),
      sensor_(config.free, config.values),
      prior_(MakeSensorPrior(config, options.default_prior_sizes)),
      free_(config.free.Gather(config.values)),
      loss_(MakeLoss(options)) {
  failure_ = observations_->failure;
  excluded_.assign(failure_.empty() ? observations_->size() : 0, 0);
  MakeTargetBlocks();
  MakeCosts();
  if (!prior_.empty()) prior_cost_ = std::make_unique<ceres::NormalPrior>(prior_.sqrt_information, prior_.mean);
}

Bundle::~Bundle() = default;

// The targets to adjust: surveyed with a sigma, or tie targets; observed.
void Bundle::MakeTargetBlocks() {
  const std::size_t n = excluded_.size();
  const std::size_t targets = observations_->frames.size();
  std::vector<std::size_t> observations_of(targets, 0);
  for (std::size_t i = 0; i < n; ++i) ++observations_of[observations_->target[i]];
  adjusted_index_.assign(targets, -1);
  for (std::size_t p = 0; p < targets; ++p) {
    const TargetBlockKind kind = observations_->target_block[p];
    if (kind == TargetBlockKind::kFixed || observations_of[p] == 0) continue;
    adjusted_index_[p] = static_cast<int>(adjusted_targets_.size());
    adjusted_targets_.push_back(static_cast<int>(p));
    const double sigma = kind == TargetBlockKind::kSurveyed ? observations_->target_sigma_m[p] : 0.0;
    block_priors_.push_back({sigma});
    // The survey: offset ~ N(0, sigma^2 I), as the residual offset / sigma.
    // A tie target has none.
    offset_priors_.push_back(sigma > 0 ? std::make_unique<ceres::NormalPrior>(Eigen::Matrix3d::Identity() / sigma,
                                                                              ceres::Vector::Zero(3))
                                       : nullptr);
  }
  offsets_.assign(3 * adjusted_targets_.size(), 0.0);
}

// One store of costs per kind, for observations of fixed targets and of
// adjusted ones, filled in the grouped order.
void Bundle::MakeCosts() {
  const std::size_t n = excluded_.size();
  std::vector<std::size_t> capacity(2 * kNumKinds, 0);
  auto store_of = [&](std::size_t i) {
    return 2 * static_cast<std::size_t>(observations_->kind[i]) + (adjusted_index_[observations_->target[i]] < 0 ? 0 : 1);
  };
  for (std::size_t i = 0; i < n; ++i) ++capacity[store_of(i)];
  costs_.resize(2 * kNumKinds);
  for (int s = 0; s < 2 * kNumKinds; ++s) {
    if (capacity[s] == 0) continue;
    costs_[s] = MakeObservationCosts(static_cast<ObservationKind>(s / 2), s % 2 == 1, capacity[s],
                                     observations_.get(), &sensor_);
  }
  cost_of_.resize(n);
  grouped_order_ = GroupedByAdjustedTarget();
  for (const std::size_t i : grouped_order_) {
    ObservationCosts& store = *costs_[store_of(i)];
    store.Add(i, &excluded_);
    cost_of_[i] = &store[store.size() - 1];
  }
}

void Bundle::MakeChainCosts() {
  const CorrelatedErrors& chain = observations_->correlated;
  const int c = chain.size();
  states_.assign(static_cast<std::size_t>(c) * chain.num_knots(), 0.0);
  chained_costs_.resize(cost_of_.size());
  for (std::size_t i = 0; i < cost_of_.size(); ++i) {
    chained_costs_[i] = std::make_unique<ChainedObservationCost>(cost_of_[i], &chain, i, &excluded_);
  }
  chain_priors_.push_back(std::make_unique<ceres::NormalPrior>(ceres::Matrix::Identity(c, c), ceres::Vector::Zero(c)));
  for (std::size_t k = 1; k < chain.num_knots(); ++k) {
    chain_priors_.push_back(std::make_unique<GaussMarkovStepCost>(chain, k));
  }
}

std::vector<std::size_t> Bundle::GroupedByAdjustedTarget() const {
  // A counting sort by adjusted target (the observations of fixed targets
  // last), stable: each target's observations keep their order.
  const std::size_t n = excluded_.size();
  const std::size_t adjusted = adjusted_targets_.size();
  std::vector<std::size_t> start(adjusted + 2, 0);
  auto bucket = [&](std::size_t i) {
    const int a = adjusted_index_[observations_->target[i]];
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
  const int a = adjusted_index_[observations_->target[i]];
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
  if (has_chain()) {
    AddChainToCeresProblem();
    return;
  }
  for (const std::size_t i : grouped_order_) {
    const double* parameters[2];
    ParametersOf(i, parameters);
    auto* cost = const_cast<ObservationCost*>(cost_of_[i]);  // Ceres evaluates it; it is not changed
    if (parameters[1] == nullptr) {
      ceres_problem_->AddResidualBlock(cost, loss_.get(), free_.data());
    } else {
      ceres_problem_->AddResidualBlock(cost, loss_.get(), free_.data(), const_cast<double*>(parameters[1]));
    }
  }
  if (prior_cost_) ceres_problem_->AddResidualBlock(prior_cost_.get(), nullptr, free_.data());
}

// The observations with their knots' states, and the chain's priors.
void Bundle::AddChainToCeresProblem() {
  // Made here, not with the bundle: only a Ceres solve of the chain needs
  // them (the bundle's own, in time order, and every pass do without).
  MakeChainCosts();
  const CorrelatedErrors& chain = observations_->correlated;
  const int c = chain.size();
  for (std::size_t k = 0; k < chain.num_knots(); ++k) ceres_problem_->AddParameterBlock(states_.data() + c * k, c);
  for (std::size_t i = 0; i < cost_of_.size(); ++i) {
    const double* parameters[2];
    ParametersOf(i, parameters);
    double* state = states_.data() + c * static_cast<std::size_t>(chain.knot_of[i]);
    std::vector<double*> blocks = {free_.data()};
    if (parameters[1] != nullptr) blocks.push_back(const_cast<double*>(parameters[1]));
    blocks.push_back(state);
    ceres_problem_->AddResidualBlock(chained_costs_[i].get(), loss_.get(), blocks);
  }
  ceres_problem_->AddResidualBlock(chain_priors_[0].get(), nullptr, states_.data());
  for (std::size_t k = 1; k < chain.num_knots(); ++k) {
    ceres_problem_->AddResidualBlock(chain_priors_[k].get(), nullptr, states_.data() + c * (k - 1),
                                     states_.data() + c * k);
  }
  if (prior_cost_) ceres_problem_->AddResidualBlock(prior_cost_.get(), nullptr, free_.data());
}

BundleSolveReport Bundle::Solve() {
  BundleSolveReport report;
  if (!failure_.empty()) return report;
  if (SolvesChainItself()) return SolveWithChain();
  if (!ceres_problem_) BuildCeresProblem();
  // A tie target with every observation excluded has no residual left to
  // place it: it is held where it is until an observation comes back.
  std::vector<std::size_t> used(adjusted_targets_.size(), 0);
  for (std::size_t i = 0; i < cost_of_.size(); ++i) {
    const int a = adjusted_index_[observations_->target[i]];
    if (a >= 0 && !excluded_[i]) ++used[a];
  }
  for (std::size_t a = 0; a < adjusted_targets_.size(); ++a) {
    double* block = offsets_.data() + 3 * a;
    const bool held = !offset_priors_[a] && used[a] == 0;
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
    for (std::size_t a = 0; a < adjusted_targets_.size(); ++a) {
      ordering->AddElementToGroup(offsets_.data() + 3 * a, kTargetEliminationGroup);
    }
    ordering->AddElementToGroup(free_.data(), kTargetEliminationGroup + 1);
    solver_options.linear_solver_type = ceres::DENSE_SCHUR;
    solver_options.linear_solver_ordering = ordering;
  }
  if (has_chain()) {
    // The states chain every knot to the next and touch the terms and the
    // targets: a sparse problem, factorised whole (SuiteSparse's CHOLMOD
    // where Ceres has it, Eigen's otherwise).
    solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver_options.linear_solver_ordering = nullptr;
    solver_options.sparse_linear_algebra_library_type =
        ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ? ceres::SUITE_SPARSE
                                                                               : ceres::EIGEN_SPARSE;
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

void Bundle::Evaluate(std::vector<double>& whitened_squared, std::vector<Eigen::Vector3d>& error_m,
                      std::vector<Eigen::Vector3d>* decorrelated) const {
  const std::size_t n = num_observations();
  whitened_squared.resize(n);
  error_m.resize(n);
  std::vector<double> residuals(has_chain() || decorrelated != nullptr ? 3 * n : 0, 0.0);
  internal::ForEachChunk(n, options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      const double* parameters[2];
      ParametersOf(i, parameters);
      const ObservationCost& cost = CostOf(i);
      cost.EvaluateAlways(parameters, r.data(), nullptr);
      whitened_squared[i] = r.squaredNorm();
      if (!residuals.empty()) Eigen::Map<Eigen::Vector3d>(residuals.data() + 3 * i) = r;
      // r = W e, W lower triangular (the kind's rows of it; the rest zero).
      const Eigen::Matrix3d& w = observations_->sqrt_information[i];
      if (cost.rows() == 3) {
        error_m[i] = w.triangularView<Eigen::Lower>().solve(r);
      } else {
        const Eigen::Matrix2d w2 = w.topLeftCorner<2, 2>();
        const Eigen::Vector2d r2 = r.head<2>();
        error_m[i] << w2.triangularView<Eigen::Lower>().solve(r2), 0;
      }
    }
  });
  // Correlated in time: the decorrelated residuals' chi-square (the
  // innovations), what the outlier test and the variance factor see.
  if (has_chain()) {
    std::vector<int> rows(n);
    for (std::size_t i = 0; i < n; ++i) rows[i] = CostOf(i).rows();
    std::vector<double> innovations;
    whitened_squared = Innovations(observations_->correlated, rows, residuals, excluded_,
                                   decorrelated != nullptr ? &innovations : nullptr);
    residuals.swap(innovations);
  }
  if (decorrelated == nullptr) return;
  decorrelated->resize(n);
  for (std::size_t i = 0; i < n; ++i) (*decorrelated)[i] = Eigen::Map<const Eigen::Vector3d>(residuals.data() + 3 * i);
}

std::vector<Bundle::Linearisation> Bundle::Linearise(const std::vector<bool>& use) const {
  const int k = sensor_.layout.size();
  std::vector<std::size_t> wanted;
  for (std::size_t i = 0; i < use.size(); ++i) {
    if (use[i]) wanted.push_back(i);
  }
  std::vector<Linearisation> out(wanted.size());
  internal::ForEachChunk(wanted.size(), options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    std::vector<double> sensor(3 * k);
    for (std::size_t w = begin; w < end; ++w) {
      const std::size_t i = wanted[w];
      const double* parameters[2];
      ParametersOf(i, parameters);
      const ObservationCost& cost = CostOf(i);
      const int m = cost.rows();
      double r[3] = {0, 0, 0}, target[9] = {0};
      double* jacobians[] = {sensor.data(), parameters[1] != nullptr ? target : nullptr};
      cost.EvaluateAlways(parameters, r, jacobians);
      // r = W e and J_w = W J, W lower triangular (its rows x rows): e and J
      // by one triangular solve each.
      const Eigen::MatrixXd root = observations_->sqrt_information[i].topLeftCorner(m, m);
      const auto lower = root.triangularView<Eigen::Lower>();
      Linearisation& l = out[w];
      l.rows = m;
      l.error.head(m) = lower.solve(Eigen::Map<const Eigen::VectorXd>(r, m));
      l.sensor_jacobian = Eigen::MatrixXd::Zero(3, k);
      l.sensor_jacobian.topRows(m) =
          lower.solve(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
              sensor.data(), m, k));
      if (parameters[1] != nullptr) {
        l.block = adjusted_index_[observations_->target[i]];
        l.target_jacobian.topRows(m) =
            lower.solve(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(target, m, 3));
      }
    }
  });
  return out;
}

void Bundle::NormalEquations(const std::vector<bool>& use, Eigen::MatrixXd& information,
                             Eigen::VectorXd& gradient) const {
  ReducedSystem reduced = std::move(Pass({{&use, false, true}}).front());
  information = std::move(reduced.information);
  gradient = std::move(reduced.gradient);
}

Eigen::MatrixXd Bundle::Information(const std::vector<bool>& use, bool with_loss, bool with_prior) const {
  return Informations({{&use, with_loss, with_prior}}).front();
}

std::vector<Eigen::MatrixXd> Bundle::Informations(const std::vector<InformationRequest>& requests) const {
  std::vector<PassRequest> pass;
  for (const InformationRequest& q : requests) pass.push_back({q.use, q.with_loss, false, q.targets != nullptr});
  std::vector<ReducedSystem> reduced = Pass(pass);
  std::vector<Eigen::MatrixXd> informations;
  for (std::size_t q = 0; q < requests.size(); ++q) {
    if (requests[q].with_prior && prior_cost_) reduced[q].information += prior_.information;
    if (requests[q].targets != nullptr) *requests[q].targets = std::move(reduced[q].targets);
    informations.push_back(std::move(reduced[q].information));
  }
  return informations;
}

std::vector<ReducedSystem> Bundle::ChainPass(const std::vector<PassRequest>& requests) const {
  const int k = sensor_.layout.size();
  const std::size_t n = num_observations();
  // Every wanted observation's whitened rows before its state, once.
  std::vector<char> wanted(n, 0);
  bool with_loss = false;
  for (const PassRequest& q : requests) {
    for (std::size_t i = 0; i < n; ++i) wanted[i] |= (*q.use)[i] ? 1 : 0;
    with_loss |= q.with_loss && loss_ != nullptr;
  }
  std::vector<double> buffer;
  EvaluateChainRows(wanted, buffer);
  // The loss's weights are those of the decorrelated residuals, as the solve's.
  const std::vector<double> unit(n, 1.0);
  const std::vector<double> weights = with_loss ? LossWeights(InnovationChiSquares()) : unit;
  std::vector<ReducedSystem> reduced;
  for (const PassRequest& q : requests) {
    std::vector<char> use(n, 0);
    for (std::size_t i = 0; i < n; ++i) use[i] = (*q.use)[i] ? 1 : 0;
    reduced.push_back(ReduceWithChain(k, ChainRowsOf(buffer, use, q.with_loss ? weights : unit),
                                      observations_->correlated, block_priors_, offsets_, q.want_gradient,
                                      q.want_targets, ChainElimination::kAutomatic, options_.num_threads));
  }
  return reduced;
}

std::vector<ReducedSystem> Bundle::Pass(const std::vector<PassRequest>& requests) const {
  if (has_chain()) return ChainPass(requests);
  const int k = sensor_.layout.size();
  const std::size_t m = requests.size();
  std::vector<NormalEquationSums> totals;
  for (const PassRequest& q : requests) totals.emplace_back(k, q.want_gradient);
  auto compute = [&](std::size_t begin, std::size_t end, std::size_t) {
    std::vector<NormalEquationSums> partial;
    for (const PassRequest& q : requests) partial.emplace_back(k, q.want_gradient);
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, geo::kNumTerms> j(3, k);
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> j_p;
    Eigen::Vector3d r;  // a kind of fewer rows leaves the rest zero (set below)
    for (std::size_t i = begin; i < end; ++i) {
      bool wanted = false;
      for (const PassRequest& q : requests) wanted |= (*q.use)[i];
      if (!wanted) continue;
      const double* parameters[2];
      ParametersOf(i, parameters);
      double* jacobians[] = {j.data(), parameters[1] != nullptr ? j_p.data() : nullptr};
      const ObservationCost& cost = CostOf(i);
      if (cost.rows() < 3) r.setZero();
      cost.EvaluateAlways(parameters, r.data(), jacobians);
      double rho[3] = {1, 0, 0};
      if (loss_) loss_->Evaluate(r.squaredNorm(), rho);
      const WhitenedRows rows{cost.rows(), r.data(), j.data(), jacobians[1],
                              adjusted_index_[observations_->target[i]]};
      for (std::size_t q = 0; q < m; ++q) {
        if ((*requests[q].use)[i]) partial[q].Add(rows, requests[q].with_loss && loss_ ? rho[1] : 1.0);
      }
    }
    return partial;
  };
  auto merge = [&](std::vector<NormalEquationSums>&& partial) {
    for (std::size_t q = 0; q < m; ++q) totals[q].Merge(partial[q]);
  };
  internal::ForEachChunkInOrder(num_observations(), options_.num_threads, compute, merge);
  std::vector<ReducedSystem> reduced;
  for (const NormalEquationSums& sums : totals) reduced.push_back(Reduce(sums, block_priors_, offsets_));
  return reduced;
}

}  // namespace eocal::calib
