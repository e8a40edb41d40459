// The nonlinear estimate: Ceres on the exact model, whitened by each
// sighting's propagated covariance, with a robust loss, seeded by the linear
// estimate.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "eocal/calib/linear_estimator.h"
#include "eocal/calib/noise_model.h"
#include "eocal/calib/problem.h"

namespace eocal::calib {

enum class Loss {
  kNone,    ///< plain least squares
  kHuber,   ///< quadratic up to the scale, linear beyond
  kCauchy,  ///< quadratic up to the scale, logarithmic beyond: far outliers count for ~nothing
};

/// "none", "huber", "cauchy".
const char* LossName(Loss loss);

struct NonlinearOptions {
  Loss loss = Loss::kHuber;
  /// Scale of the robust loss, on the norm of the whitened 3-D residual
  /// (dimensionless, in standard deviations). Ceres' HuberLoss(a) and
  /// CauchyLoss(a) take it as the threshold on the norm, not its square.
  /// 3.0: a clean sighting's whitened norm is below it 97 % of the time
  /// (chi-square, 3 degrees of freedom: P(chi2 < 9) = 0.971), so the loss
  /// leaves good data nearly untouched.
  double loss_scale = 3.0;
  /// After the solve a sighting whose whitened squared residual exceeds this
  /// is listed as an outlier: the chi-square 99.9 % point for 3 degrees of
  /// freedom, so about 1 clean sighting in 1000 is listed by chance.
  double outlier_chi_square = 16.266;
  /// The covariance treats directions of the information matrix whose
  /// eigenvalue is below this fraction of the largest as its null space: when
  /// there are any, ceres::Covariance uses DENSE_SVD with null_space_rank -1
  /// (their variance is not determined, and the warnings say so); otherwise
  /// SPARSE_QR.
  double null_space_tolerance = 1e-12;
  /// A zero-mean normal prior on each angle with this standard deviation
  /// (ceres::NormalPrior). Installation errors are a few milliradians
  /// (the paper's section 2.4.1), so 10 deg says nothing about any direction
  /// the data determines (its information, 33 rad^-2, is ~1e-5 of theirs)
  /// but stops the solver drifting along one it does not, where it stays at
  /// zero as in the linear minimum-norm solution. 0 disables it.
  double prior_std_rad = 10 * geo::kRadPerDeg;
  /// With a robust loss: after the solve, the sightings beyond
  /// outlier_chi_square are set aside and the rest solved again, every
  /// sighting being classified afresh against each new estimate, until the
  /// set stops changing or after this many rounds (0: the loss alone). The
  /// loss alone is pulled off by a large consistent contamination (a wrong
  /// point tracked in 20-30 % of the sightings, tests/calib/robust_test.cc);
  /// with the rounds both losses hold to 50 %.
  int outlier_rejection_rounds = 10;
  /// Iteration limit of the Levenberg-Marquardt solve.
  int max_iterations = 50;
  /// Threads for the residual and Jacobian evaluations.
  int num_threads = 1;
  /// Compute the covariance (a Monte Carlo study, which measures the
  /// scatter instead, turns it off).
  bool compute_covariance = true;
};

/// A sighting the robust solve set aside.
struct Outlier {
  std::size_t observation = 0;     ///< index into CalibrationProblem::observations
  double whitened_squared = 0;     ///< its chi-square (3 dof) at the solution
  double residual_m = 0;           ///< length of its 3-D residual (metres)
};

struct NonlinearSummary {
  geo::InstallationErrors errors_rad = geo::InstallationErrors::Zero();
  /// Covariance of errors_rad (rad^2), from ceres::Covariance at the solution.
  Matrix5d covariance_rad2 = Matrix5d::Zero();
  bool covariance_computed = false;
  /// The information's smallest eigenvalue is below null_space_tolerance of
  /// its largest: the covariance is the SVD pseudo-inverse.
  bool rank_deficient = false;
  /// Whitened information sum J_i^T J_i over the sightings kept (1/rad^2),
  /// without the loss: the Fisher information of this geometry and noise.
  Matrix5d information = Matrix5d::Zero();
  /// A-posteriori variance factor: the kept sightings' whitened squared
  /// residuals over their degrees of freedom (3 n - 5). About 1 when the
  /// noise model fits the data.
  double variance_factor = 0;
  std::size_t degrees_of_freedom = 0;
  std::vector<Outlier> outliers;  ///< ordered by observation
  /// Per observation: the residual east, north, up (m) and its chi-square.
  std::vector<Eigen::Vector3d> residual_enu_m;
  std::vector<double> whitened_squared;
  int iterations = 0;
  bool usable = false;     ///< Ceres' IsSolutionUsable(), and everything finite
  std::string failure;     ///< why not usable, or why the covariance is missing
  bool converged = false;  ///< usable, and stopped by a tolerance, not the iteration limit
  std::string solver_report;  ///< Ceres' brief report
};

/// Solves from `seed_rad` (the linear estimate), whitening each residual by
/// its observation's covariance (SightingCovariances).
NonlinearSummary EstimateNonlinear(const CalibrationProblem& problem,
                                   const std::vector<Eigen::Matrix3d>& covariances,
                                   const geo::InstallationErrors& seed_rad,
                                   const NonlinearOptions& options = {});

}  // namespace eocal::calib
