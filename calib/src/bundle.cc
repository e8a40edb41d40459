#include "eocal/calib/bundle.h"

#include <ceres/normal_prior.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <thread>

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

Bundle::Bundle(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
               const SensorConfig& config, const BundleOptions& options)
    : options_(options), loss_(MakeLoss(options)) {
  sensor_ = SensorBlock(config.free, config.values);
  free_ = config.free.Gather(config.values);
  for (const ControlPoint& p : problem.control_points) {
    const geo::EnuFrame frame(p.position);
    targets_.push_back({frame.ecef_from_enu().transpose(), frame.origin_in_ecef_m()});
  }
  const std::size_t n = problem.observations.size();
  excluded_.assign(n, false);
  costs_.reserve(n);
  covariance_factors_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Observation& o = problem.observations[i];
    const Eigen::Matrix3d& covariance = covariances[i];
    const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
    if (llt.info() != Eigen::Success || !covariance.allFinite() ||
        !(llt.matrixL().toDenseMatrix().diagonal().array() > 0).all()) {
      failure_ = "the noise model leaves the error covariance of the sighting on line " +
                 std::to_string(o.line) +
                 " singular, so it cannot be whitened (give every measurement a sigma > 0)";
      costs_.clear();
      covariance_factors_.clear();
      excluded_.clear();
      return;
    }
    const Eigen::Matrix3d l = llt.matrixL();
    covariance_factors_.push_back(l);
    // W = L^-1: then W^T W = (L L^T)^-1 = S^-1.
    const Eigen::Matrix3d sqrt_information =
        l.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
    const Eigen::Vector3d platform =
        geo::EcefFromGeodetic({o.sighting.lat_rad, o.sighting.lon_rad, o.sighting.height_m});
    const SightingResidual residual(geo::GeometryOf(o.sighting, platform),
                                    &targets_[o.control_point], sqrt_information, &sensor_);
    costs_.emplace_back(MakeSightingCost(residual, /*adjusted_target=*/false));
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

void Bundle::BuildCeresProblem() {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // The outlier rounds take sightings out and put them back.
  problem_options.enable_fast_removal = true;
  ceres_problem_ = std::make_unique<ceres::Problem>(problem_options);
  ceres_problem_->AddParameterBlock(free_.data(), static_cast<int>(free_.size()));
  blocks_.assign(costs_.size(), nullptr);
  for (std::size_t i = 0; i < costs_.size(); ++i) {
    if (excluded_[i]) continue;
    blocks_[i] = ceres_problem_->AddResidualBlock(costs_[i].get(), loss_.get(), free_.data());
  }
  if (prior_) ceres_problem_->AddResidualBlock(prior_.get(), nullptr, free_.data());
}

void Bundle::SetExcluded(const std::vector<bool>& excluded) {
  if (ceres_problem_) {
    for (std::size_t i = 0; i < costs_.size(); ++i) {
      if (excluded[i] == excluded_[i]) continue;
      if (excluded[i]) {
        ceres_problem_->RemoveResidualBlock(blocks_[i]);
        blocks_[i] = nullptr;
      } else {
        blocks_[i] = ceres_problem_->AddResidualBlock(costs_[i].get(), loss_.get(), free_.data());
      }
    }
  }
  excluded_ = excluded;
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
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, ceres_problem_.get(), &summary);
  report.brief_report = summary.BriefReport();
  report.iterations = static_cast<int>(summary.iterations.size());
  report.usable = summary.IsSolutionUsable() && free_.allFinite() && std::isfinite(summary.final_cost);
  report.converged = report.usable && summary.termination_type == ceres::CONVERGENCE;
  return report;
}

template <typename F>
void Bundle::ForEachObservation(const F& f) const {
  const std::size_t n = costs_.size();
  const int threads = std::max(1, std::min<int>(options_.num_threads, static_cast<int>(n / 4096)));
  if (threads == 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&f, n, t, threads] {
      for (std::size_t i = n * t / threads; i < n * (t + 1) / threads; ++i) f(i);
    });
  }
  for (std::thread& thread : pool) thread.join();
}

void Bundle::Evaluate(std::vector<Eigen::Vector3d>& whitened,
                      std::vector<Eigen::Vector3d>& enu_m) const {
  whitened.resize(costs_.size());
  enu_m.resize(costs_.size());
  const double* parameters[] = {free_.data()};
  ForEachObservation([&](std::size_t i) {
    costs_[i]->Evaluate(parameters, whitened[i].data(), nullptr);
    // r = W e  =>  e = W^-1 r = L r.
    enu_m[i] = covariance_factors_[i] * whitened[i];
  });
}

void Bundle::NormalEquations(const std::vector<bool>& use, Eigen::MatrixXd& information,
                             Eigen::VectorXd& gradient) const {
  const int k = sensor_.layout.size();
  const std::size_t n = costs_.size();
  const double* parameters[] = {free_.data()};
  const int threads = std::max(1, std::min<int>(options_.num_threads, static_cast<int>(n / 4096)));
  std::vector<Eigen::MatrixXd> partial_h(threads, Eigen::MatrixXd::Zero(k, k));
  std::vector<Eigen::VectorXd> partial_g(threads, Eigen::VectorXd::Zero(k));
  auto accumulate = [&](int t) {
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, geo::kNumTerms> j(3, k);
    Eigen::Vector3d r;
    double* jacobians[] = {j.data()};
    for (std::size_t i = n * t / threads; i < n * (t + 1) / threads; ++i) {
      if (!use[i]) continue;
      costs_[i]->Evaluate(parameters, r.data(), jacobians);
      partial_h[t].noalias() += j.transpose() * j;
      partial_g[t].noalias() += j.transpose() * r;
    }
  };
  if (threads == 1) {
    accumulate(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(accumulate, t);
    for (std::thread& thread : pool) thread.join();
  }
  information = Eigen::MatrixXd::Zero(k, k);
  gradient = Eigen::VectorXd::Zero(k);
  for (int t = 0; t < threads; ++t) {  // in thread order: reproducible
    information += partial_h[t];
    gradient += partial_g[t];
  }
}

Eigen::MatrixXd Bundle::Information(const std::vector<bool>& use, bool with_loss,
                                    bool with_prior) const {
  return Informations({{&use, with_loss, with_prior}}).front();
}

std::vector<Eigen::MatrixXd> Bundle::Informations(
    const std::vector<InformationRequest>& requests) const {
  const int k = sensor_.layout.size();
  const std::size_t n = costs_.size(), m = requests.size();
  const double* parameters[] = {free_.data()};
  const int threads = std::max(1, std::min<int>(options_.num_threads, static_cast<int>(n / 4096)));
  // partial[t * m + q]: thread t's sum for request q (upper triangle).
  std::vector<Eigen::MatrixXd> partial(threads * m, Eigen::MatrixXd::Zero(k, k));
  auto accumulate = [&](int t) {
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, geo::kNumTerms> j(3, k);
    Eigen::Vector3d r;
    double* jacobians[] = {j.data()};
    for (std::size_t i = n * t / threads; i < n * (t + 1) / threads; ++i) {
      bool wanted = false;
      for (const InformationRequest& q : requests) wanted |= (*q.use)[i];
      if (!wanted) continue;
      costs_[i]->Evaluate(parameters, r.data(), jacobians);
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
  };
  if (threads == 1) {
    accumulate(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(accumulate, t);
    for (std::thread& thread : pool) thread.join();
  }
  std::vector<Eigen::MatrixXd> informations(m, Eigen::MatrixXd::Zero(k, k));
  for (std::size_t q = 0; q < m; ++q) {
    for (int t = 0; t < threads; ++t) informations[q] += partial[t * m + q];  // thread order: reproducible
    Eigen::MatrixXd& h = informations[q];
    h.triangularView<Eigen::StrictlyLower>() = h.transpose();
    if (requests[q].with_prior && prior_) h.diagonal() += prior_information_diagonal_;
  }
  return informations;
}

}  // namespace eocal::calib
