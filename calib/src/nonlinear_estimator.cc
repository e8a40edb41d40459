#include "eocal/calib/nonlinear_estimator.h"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "eocal/calib/control_point_residual.h"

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

ceres::LossFunction* MakeLoss(const NonlinearOptions& options) {
  switch (options.loss) {
    case Loss::kNone:
      return nullptr;
    case Loss::kHuber:
      return new ceres::HuberLoss(options.loss_scale);
    case Loss::kCauchy:
      return new ceres::CauchyLoss(options.loss_scale);
  }
  return nullptr;
}

}  // namespace

namespace {

// One robust solve from `seed_rad`, with its residuals, outliers, information
// and covariance.
NonlinearSummary SolveOnce(const CalibrationProblem& problem,
                           const std::vector<Eigen::Matrix3d>& covariances,
                           const geo::InstallationErrors& seed_rad,
                           const NonlinearOptions& options) {
  const std::size_t n = problem.observations.size();
  std::vector<geo::EnuFrame> frames;
  for (const ControlPoint& p : problem.control_points) frames.emplace_back(p.position);

  NonlinearSummary summary;
  summary.errors_rad = seed_rad;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;  // evaluated again after the solve
  std::vector<Eigen::Matrix3d> covariance_factors;          // L with S = L L^T, per sighting
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  const std::unique_ptr<ceres::LossFunction> loss(MakeLoss(options));  // one for every sighting
  for (std::size_t i = 0; i < n; ++i) {
    const Observation& o = problem.observations[i];
    const geo::EnuFrame& frame = frames[o.control_point];
    const Eigen::Matrix3d& covariance = covariances[i];
    const Eigen::Vector3d platform =
        geo::EcefFromGeodetic({o.sighting.lat_rad, o.sighting.lon_rad, o.sighting.height_m});
    const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
    if (llt.info() != Eigen::Success || !covariance.allFinite() ||
        !(llt.matrixL().toDenseMatrix().diagonal().array() > 0).all()) {
      summary.failure = "the noise model leaves the error covariance of the sighting on line " +
                        std::to_string(o.line) +
                        " singular, so it cannot be whitened (give every measurement a sigma > 0)";
      return summary;
    }
    const Eigen::Matrix3d l = llt.matrixL();
    covariance_factors.push_back(l);
    // W = L^-1: then W^T W = (L L^T)^-1 = S^-1.
    const Eigen::Matrix3d sqrt_information = l.triangularView<Eigen::Lower>().solve(
        Eigen::Matrix3d::Identity());
    costs.emplace_back(ControlPointResidual::Create(
        geo::GeometryOf(o.sighting, platform), frame.ecef_from_enu().transpose(),
        frame.origin_in_ecef_m(), sqrt_information, problem.lever_arm_in_body_m));
    ceres_problem.AddResidualBlock(costs.back().get(), loss.get(), summary.errors_rad.data());
  }

  std::unique_ptr<ceres::CostFunction> prior;
  if (options.prior_std_rad > 0) {
    const ceres::Matrix a = ceres::Matrix::Identity(geo::kNumParameters, geo::kNumParameters) /
                            options.prior_std_rad;
    prior = std::make_unique<ceres::NormalPrior>(a, ceres::Vector::Zero(geo::kNumParameters));
    ceres_problem.AddResidualBlock(prior.get(), nullptr, summary.errors_rad.data());
  }

  ceres::Solver::Options solver_options;
  // Five parameters: the 5 x 5 normal equations are the cheap and, with all
  // angles in radians, well-scaled way to solve each step.
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  // Steps below 1e-8 of the angles' size (~1e-10 rad) change nothing a user
  // can see; stopping there also ends the slow drift along a direction the
  // data does not determine.
  solver_options.function_tolerance = 1e-10;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-8;
  ceres::Solver::Summary solver_summary;
  ceres::Solve(solver_options, &ceres_problem, &solver_summary);
  summary.solver_report = solver_summary.BriefReport();
  summary.iterations = static_cast<int>(solver_summary.iterations.size());
  summary.usable = solver_summary.IsSolutionUsable() && summary.errors_rad.allFinite() &&
                   std::isfinite(solver_summary.final_cost);
  if (!summary.usable) summary.failure = "Ceres found no usable solution: " + solver_summary.BriefReport();
  summary.converged = summary.usable && solver_summary.termination_type == ceres::CONVERGENCE;

  // Residuals, outliers, the variance factor and the Fisher information at
  // the solution, without the loss.
  summary.residual_enu_m.resize(n);
  summary.whitened_squared.resize(n);
  double kept_chi_square = 0;
  std::size_t kept = 0;
  const double* parameters[] = {summary.errors_rad.data()};
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d r;
    Eigen::Matrix<double, 3, geo::kNumParameters, Eigen::RowMajor> j =
        Eigen::Matrix<double, 3, geo::kNumParameters, Eigen::RowMajor>::Zero();
    double* jacobians[] = {j.data()};
    costs[i]->Evaluate(parameters, r.data(), jacobians);
    // r = W e  =>  e = W^-1 r = L r.
    summary.residual_enu_m[i] = covariance_factors[i] * r;
    summary.whitened_squared[i] = r.squaredNorm();
    if (summary.whitened_squared[i] > options.outlier_chi_square) {
      summary.outliers.push_back({i, summary.whitened_squared[i], summary.residual_enu_m[i].norm()});
      continue;
    }
    kept_chi_square += summary.whitened_squared[i];
    ++kept;
    summary.information.noalias() += j.transpose() * j;
  }
  if (3 * kept > geo::kNumParameters) {
    summary.degrees_of_freedom = 3 * kept - geo::kNumParameters;
    summary.variance_factor = kept_chi_square / summary.degrees_of_freedom;
  }

  // The covariance is (J^T J)^-1 for the problem's Jacobian as Ceres
  // evaluates it at the solution (loss corrections and the prior included).
  // ceres::Covariance on the full problem would factor the 3N x 5 Jacobian
  // (SuiteSparse QR: a third of the run time at 10^5 sightings); instead it
  // is given the 5 x 5 square root R (R^T R = J^T J) as one NormalPrior block,
  // whose covariance is the same matrix, and always uses DENSE_SVD with
  // null_space_rank -1, so a rank-deficient problem gets the documented
  // pseudo-inverse.
  const Eigen::SelfAdjointEigenSolver<Matrix5d> data_eigen(summary.information);
  summary.rank_deficient = !(data_eigen.eigenvalues()[0] >
                             options.null_space_tolerance * data_eigen.eigenvalues()[4]);
  if (solver_summary.IsSolutionUsable() && options.compute_covariance) {
    ceres::CRSMatrix jacobian;
    ceres_problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr,
                           &jacobian);
    Matrix5d jtj = Matrix5d::Zero();
    for (int row = 0; row < jacobian.num_rows; ++row) {
      for (int a = jacobian.rows[row]; a < jacobian.rows[row + 1]; ++a) {
        for (int b = jacobian.rows[row]; b < jacobian.rows[row + 1]; ++b) {
          jtj(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
        }
      }
    }
    const Eigen::SelfAdjointEigenSolver<Matrix5d> eigen(jtj);
    const Matrix5d sqrt_information = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
                                      eigen.eigenvectors().transpose();
    ceres::Problem::Options square_root_options;
    ceres::Problem square_root(square_root_options);
    geo::InstallationErrors at = summary.errors_rad;
    square_root.AddResidualBlock(new ceres::NormalPrior(sqrt_information, summary.errors_rad),
                                 nullptr, at.data());
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.null_space_rank = -1;
    covariance_options.min_reciprocal_condition_number = options.null_space_tolerance;
    ceres::Covariance covariance(covariance_options);
    const std::vector<std::pair<const double*, const double*>> blocks = {{at.data(), at.data()}};
    if (!jtj.allFinite()) {
      summary.failure = "the Jacobian at the solution is not finite, so no covariance";
    } else if (covariance.Compute(blocks, &square_root)) {
      summary.covariance_computed =
          covariance.GetCovarianceBlock(at.data(), at.data(), summary.covariance_rad2.data());
      // Symmetric to the last bit, so that the correlations written are too.
      summary.covariance_rad2 =
          (0.5 * (summary.covariance_rad2 + summary.covariance_rad2.transpose())).eval();
    }
    if (!summary.covariance_computed || !summary.covariance_rad2.allFinite()) {
      summary.covariance_computed = false;
      if (summary.failure.empty()) summary.failure = "ceres::Covariance could not compute the covariance";
    }
  }
  return summary;
}

}  // namespace

NonlinearSummary EstimateNonlinear(const CalibrationProblem& problem,
                                   const std::vector<Eigen::Matrix3d>& covariances,
                                   const geo::InstallationErrors& seed_rad,
                                   const NonlinearOptions& options) {
  NonlinearSummary summary = SolveOnce(problem, covariances, seed_rad, options);
  if (options.loss == Loss::kNone || options.outlier_rejection_rounds <= 0 || !summary.usable) {
    return summary;
  }
  // Iterated rejection: solve on the sightings that fit, classify every
  // sighting again against the new estimate, until the set of outliers
  // stops changing. Each round's estimate comes from inliers only.
  std::vector<std::size_t> outliers;
  for (const Outlier& o : summary.outliers) outliers.push_back(o.observation);
  for (int round = 0; round < options.outlier_rejection_rounds && !outliers.empty(); ++round) {
    CalibrationProblem inliers;
    inliers.control_points = problem.control_points;
    inliers.lever_arm_in_body_m = problem.lever_arm_in_body_m;
    std::vector<Eigen::Matrix3d> inlier_covariances;
    std::size_t k = 0;
    for (std::size_t i = 0; i < problem.observations.size(); ++i) {
      if (k < outliers.size() && outliers[k] == i) {
        ++k;
        continue;
      }
      inliers.observations.push_back(problem.observations[i]);
      inlier_covariances.push_back(covariances[i]);
    }
    if (inliers.observations.size() * 3 <= geo::kNumParameters) break;
    NonlinearSummary refit = SolveOnce(inliers, inlier_covariances, summary.errors_rad, options);
    if (!refit.usable) break;
    // Every sighting's residual at the refit estimate: one evaluation, no iteration.
    NonlinearOptions evaluate = options;
    evaluate.max_iterations = 0;
    evaluate.compute_covariance = false;
    evaluate.prior_std_rad = 0;
    const NonlinearSummary all = SolveOnce(problem, covariances, refit.errors_rad, evaluate);
    std::vector<std::size_t> next;
    for (const Outlier& o : all.outliers) next.push_back(o.observation);
    // The refit's estimate, covariance, information and variance factor
    // (from the inliers); residuals and outliers over every sighting.
    refit.residual_enu_m = all.residual_enu_m;
    refit.whitened_squared = all.whitened_squared;
    refit.outliers = all.outliers;
    refit.iterations += summary.iterations;
    summary = std::move(refit);
    if (next == outliers) break;
    outliers = std::move(next);
  }
  return summary;
}

}  // namespace eocal::calib
