#include "eocal/calib/bundle.h"

#include <ceres/normal_prior.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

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

}  // namespace

std::shared_ptr<const WhitenedSightings> WhitenSightings(const CalibrationProblem& problem,
                                                         const std::vector<Eigen::Matrix3d>& covariances,
                                                         int threads) {
  auto w = std::make_shared<WhitenedSightings>();
  w->has_motion = problem.has_motion;
  for (const ControlPoint& p : problem.control_points) {
    const geo::EnuFrame frame(p.position);
    w->frames.push_back({frame.ecef_from_enu().transpose(), frame.origin_in_ecef_m()});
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
      w->target[i] = o.control_point;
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
  costs_ = MakeSightingCosts(sensor_.layout.size(), /*adjusted_target=*/false, n);
  for (std::size_t i = 0; i < n; ++i) {
    costs_->Add(SightingResidual(&sightings_->geometry[i], &sightings_->frames[sightings_->target[i]],
                                 &sightings_->sqrt_information[i], &sensor_),
                &excluded_, i);
  }
  if (options_.default_prior_sizes > 0 && !sensor_.layout.empty()) {
    const Eigen::VectorXd sigma = options_.default_prior_sizes * sensor_.layout.TypicalSizes();
    prior_information_diagonal_ = sigma.cwiseAbs2().cwiseInverse();
    const ceres::Matrix a = sigma.cwiseInverse().asDiagonal();
    prior_ = std::make_unique<ceres::NormalPrior>(a, ceres::Vector::Zero(sensor_.layout.size()));
  }
}

Bundle::~Bundle() = default;

geo::SensorVector Bundle::values() const { return sensor_.layout.Scatter(free_, sensor_.held); }

void Bundle::SetValues(const geo::SensorVector& values) {
  free_ = sensor_.layout.Gather(values);  // same size: the block's address is unchanged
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
  for (std::size_t i = 0; i < costs_->size(); ++i) {
    ceres_problem_->AddResidualBlock(&(*costs_)[i], loss_.get(), free_.data());
  }
  if (prior_) ceres_problem_->AddResidualBlock(prior_.get(), nullptr, free_.data());
}

BundleSolveReport Bundle::Solve() {
  BundleSolveReport report;
  if (!failure_.empty()) return report;
  if (!ceres_problem_) BuildCeresProblem();
  ceres::Solver::Options solver_options;
  // One block of at most kNumTerms parameters: its normal equations are
  // small, and Ceres' Jacobi scaling evens out the terms' units.
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.num_threads = options_.num_threads;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.gradient_tolerance = options_.gradient_tolerance;
  solver_options.parameter_tolerance = options_.parameter_tolerance;
  solver_options.initial_trust_region_radius = options_.initial_trust_region_radius;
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
  const double* parameters[] = {free_.data()};
  internal::ForEachChunk(n, options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      Eigen::Vector3d r;
      (*costs_)[i].EvaluateAlways(parameters, r.data(), nullptr);
      whitened_squared[i] = r.squaredNorm();
      // r = W e, W lower triangular.
      enu_m[i] = sightings_->sqrt_information[i].triangularView<Eigen::Lower>().solve(r);
    }
  });
}

void Bundle::NormalEquations(const std::vector<bool>& use, Eigen::MatrixXd& information,
                             Eigen::VectorXd& gradient) const {
  const int k = sensor_.layout.size();
  const std::size_t chunks = internal::NumChunks(num_observations());
  std::vector<Eigen::MatrixXd> partial_h(chunks, Eigen::MatrixXd::Zero(k, k));
  std::vector<Eigen::VectorXd> partial_g(chunks, Eigen::VectorXd::Zero(k));
  const double* parameters[] = {free_.data()};
  internal::ForEachChunk(num_observations(), options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t t) {
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, geo::kNumTerms> j(3, k);
    Eigen::Vector3d r;
    double* jacobians[] = {j.data()};
    for (std::size_t i = begin; i < end; ++i) {
      if (!use[i]) continue;
      (*costs_)[i].EvaluateAlways(parameters, r.data(), jacobians);
      partial_h[t].noalias() += j.transpose() * j;
      partial_g[t].noalias() += j.transpose() * r;
    }
  });
  information = Eigen::MatrixXd::Zero(k, k);
  gradient = Eigen::VectorXd::Zero(k);
  for (std::size_t t = 0; t < chunks; ++t) {  // in chunk order: the same for any thread count
    information += partial_h[t];
    gradient += partial_g[t];
  }
}

Eigen::MatrixXd Bundle::Information(const std::vector<bool>& use, bool with_loss, bool with_prior) const {
  return Informations({{&use, with_loss, with_prior}}).front();
}

std::vector<Eigen::MatrixXd> Bundle::Informations(const std::vector<InformationRequest>& requests) const {
  const int k = sensor_.layout.size();
  const std::size_t m = requests.size();
  const std::size_t chunks = internal::NumChunks(num_observations());
  // partial[t * m + q]: chunk t's sum for request q (upper triangle).
  std::vector<Eigen::MatrixXd> partial(chunks * m, Eigen::MatrixXd::Zero(k, k));
  const double* parameters[] = {free_.data()};
  internal::ForEachChunk(num_observations(), options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t t) {
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, geo::kNumTerms> j(3, k);
    Eigen::Vector3d r;
    double* jacobians[] = {j.data()};
    for (std::size_t i = begin; i < end; ++i) {
      bool wanted = false;
      for (const InformationRequest& q : requests) wanted |= (*q.use)[i];
      if (!wanted) continue;
      (*costs_)[i].EvaluateAlways(parameters, r.data(), jacobians);
      double rho[3] = {1, 0, 0};
      if (loss_) loss_->Evaluate(r.squaredNorm(), rho);
      for (std::size_t q = 0; q < m; ++q) {
        if (!(*requests[q].use)[i]) continue;
        const double w = requests[q].with_loss && loss_ ? rho[1] : 1.0;
        Eigen::MatrixXd& h = partial[t * m + q];
        // J^T J of a 3-row Jacobian, upper triangle: cheaper written out
        // than a general dynamic-size product.
        for (int a = 0; a < k; ++a) {
          for (int b = a; b < k; ++b) {
            h(a, b) += w * (j(0, a) * j(0, b) + j(1, a) * j(1, b) + j(2, a) * j(2, b));
          }
        }
      }
    }
  });
  std::vector<Eigen::MatrixXd> informations(m, Eigen::MatrixXd::Zero(k, k));
  for (std::size_t q = 0; q < m; ++q) {
    for (std::size_t t = 0; t < chunks; ++t) informations[q] += partial[t * m + q];  // chunk order
    Eigen::MatrixXd& h = informations[q];
    h.triangularView<Eigen::StrictlyLower>() = h.transpose();
    if (requests[q].with_prior && prior_) h.diagonal() += prior_information_diagonal_;
  }
  return informations;
}

}  // namespace eocal::calib
