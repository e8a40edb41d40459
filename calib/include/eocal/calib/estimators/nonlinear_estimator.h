// The nonlinear estimate: Ceres on the exact model (the Bundle), whitened by
// each sighting's propagated covariance, with a robust loss and iterated
// outlier rejection, seeded by the linear estimate; its covariance.
#pragma once

#include <functional>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "eocal/calib/blocks/bundle.h"
#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/sensor_config.h"

namespace eocal::calib {

struct NonlinearOptions {
  Loss loss = Loss::kHuber;
  /// Scale of the robust loss (BundleOptions::loss_scale).
  double loss_scale = 3.0;
  /// After the solve a sighting whose whitened squared residual exceeds this
  /// is listed as an outlier: the chi-square 99.9 % point for 3 degrees of
  /// freedom, so about 1 clean sighting in 1000 is listed by chance.
  double outlier_chi_square = 16.266;
  /// The covariance treats directions of the information (scaled by each
  /// term's characteristic size, so that units do not matter) whose
  /// eigenvalue is below this fraction of the largest as its null space:
  /// they carry no variance there, and the warnings say so.
  double null_space_tolerance = 1e-12;
  /// The weak default prior on each free term, in characteristic sizes
  /// (BundleOptions::default_prior_sizes; 10 deg for an angle). 0 disables it.
  double default_prior_sizes = 200;
  /// With a robust loss: after the solve, the sightings beyond
  /// outlier_chi_square are set aside and the rest solved again, every
  /// sighting being classified afresh against each new estimate, until the
  /// set stops changing or after this many rounds (0: the loss alone). The
  /// loss alone is pulled off by a large consistent contamination (a wrong
  /// point tracked in 20-30 % of the sightings, tests/calib/robust_test.cc);
  /// with the rounds both losses hold to 50 %.
  int outlier_rejection_rounds = 10;
  /// Iteration limit of each Levenberg-Marquardt solve (0: evaluate at the
  /// seed only).
  int max_iterations = 50;
  /// Ceres' stopping tolerances (BundleOptions). A step below 1e-8 of the
  /// terms' size changes nothing a user can see; noise-free tests tighten them.
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-8;
  /// Threads for the residual and Jacobian evaluations.
  int num_threads = 1;
  /// Compute the covariance (a Monte Carlo study, which measures the
  /// scatter instead, turns it off).
  bool compute_covariance = true;
  /// BundleOptions::on_iteration, for each solve (none by default).
  std::function<void(int iteration, double cost)> on_iteration;
  /// Each stage as it begins, for a progress line: "solve", "outlier
  /// rejection round 2", "covariance" (Calibrate adds "model check", and
  /// --estimate auto its step); none by default.
  std::function<void(const std::string& stage)> on_stage;
};

/// A sighting the robust solve set aside.
struct Outlier {
  std::size_t observation = 0;     ///< index into CalibrationProblem::observations
  double whitened_squared = 0;     ///< its chi-square (3 dof) at the solution
  double residual_m = 0;           ///< length of its 3-D residual (metres)
};

/// A control point the solve adjusted (surveyed with sigma_m > 0): its
/// shift from the survey and how well the flight and the survey together
/// place it.
struct AdjustedTarget {
  int target = 0;  ///< index into CalibrationProblem::targets
  Eigen::Vector3d shift_enu_m = Eigen::Vector3d::Zero();  ///< east, north, up of the surveyed position (m)
  /// Covariance of the shift (m^2), marginal over the sensor terms; zero
  /// when no covariance was computed.
  Eigen::Matrix3d covariance_enu_m2 = Eigen::Matrix3d::Zero();
};

struct NonlinearSummary {
  /// Every term: the estimate of the free ones, the held values of the rest.
  geo::SensorVector values = geo::SensorVector::Zero();
  /// The adjusted control points, in target order, and their shifts as the
  /// bundle holds them (three per point): what an evaluation at the
  /// solution needs beside `values`.
  std::vector<AdjustedTarget> adjusted_targets;
  std::vector<double> target_offsets;
  ParameterLayout layout;  ///< the free terms, the order of the matrices below
  /// Covariance of the free terms (internal units^2): the inverse of the
  /// information Ceres solves with at the solution (loss weights and the
  /// default prior included), computed on the scaled information.
  Eigen::MatrixXd covariance;
  bool covariance_computed = false;
  /// The data's information has a direction whose scaled eigenvalue is
  /// below null_space_tolerance of its largest: the data determine nothing
  /// there, and the covariance there is the default prior's.
  bool rank_deficient = false;
  /// Whitened information sum J_i^T J_i over the sightings kept, without the
  /// loss and the prior: the Fisher information of this geometry and noise.
  Eigen::MatrixXd information;
  /// The information of the priors (the user's and the default), and each
  /// free term's share of its information that came from them rather than
  /// the flight: 1 - var(with priors) / var(the flight alone), 1 where the
  /// flight alone does not determine the term (PriorShares).
  Eigen::MatrixXd prior_information;
  Eigen::VectorXd prior_share;
  /// A-posteriori variance factor: the kept sightings' whitened squared
  /// residuals, with the adjusted points' survey priors' (|shift / sigma|^2),
  /// over their degrees of freedom (3 n - free terms: each point's three
  /// coordinates are matched by its prior's three). About 1 when the noise
  /// model fits the data.
  double variance_factor = 0;
  std::size_t degrees_of_freedom = 0;
  std::vector<Outlier> outliers;  ///< ordered by observation
  /// Per observation: the residual east, north, up (m) and its chi-square.
  std::vector<Eigen::Vector3d> residual_enu_m;
  std::vector<double> whitened_squared;
  /// Per observation: its decorrelated residual (the whitened residual, or
  /// with noise correlated in time its whitened innovation; Bundle::Evaluate):
  /// what the residual check tests for correlation in time.
  std::vector<Eigen::Vector3d> decorrelated;
  /// Per observation: whether the final solve used it (not an outlier set
  /// aside by the rejection rounds).
  std::vector<bool> used;
  int iterations = 0;
  int rejection_rounds = 0;  ///< solves after the first, on the sightings that fit
  bool usable = false;     ///< Ceres' IsSolutionUsable(), and everything finite
  std::string failure;     ///< why not usable, or why the covariance is missing
  bool converged = false;  ///< usable, and stopped by a tolerance, not the iteration limit
  std::string solver_report;  ///< Ceres' brief report
};

/// Solves from `seed` (every term's value; the free ones start there),
/// whitening each residual by its observation's covariance
/// (ObservationCovariances). `config` names the free terms and the held values.
NonlinearSummary EstimateNonlinear(const CalibrationProblem& problem,
                                   const std::vector<Eigen::Matrix3d>& covariances,
                                   const SensorConfig& config, const geo::SensorVector& seed,
                                   const NonlinearOptions& options = {});
/// As above, on observations already prepared (PrepareObservations): a solve, its
/// model check and another solve over the same sightings share them.
NonlinearSummary EstimateNonlinear(const std::shared_ptr<const PreparedObservations>& sightings,
                                   const SensorConfig& config, const geo::SensorVector& seed,
                                   const NonlinearOptions& options = {});

/// Each term's share of its information that came from the prior: 1 -
/// covariance(k, k) / C_data(k, k), C_data the inverse of `data_information`
/// (scaled as CovarianceFromInformation does); 1 for a term with a
/// component in the data's null space (the flight alone leaves it
/// undetermined), 0 when the prior adds nothing.
Eigen::VectorXd PriorShares(const Eigen::MatrixXd& data_information, const Eigen::MatrixXd& covariance,
                            const ParameterLayout& layout, double null_space_tolerance);

/// The covariance of the free terms of `layout` from their information
/// (internal units): the pseudo-inverse of the information scaled by each
/// term's characteristic size, D H D with D = diag(typical), so that the
/// null-space test compares terms of different units fairly. Directions
/// whose scaled eigenvalue is below `null_space_tolerance` of the largest
/// carry no variance; `rank_deficient`, if given, says whether there were any.
Eigen::MatrixXd CovarianceFromInformation(const Eigen::MatrixXd& information,
                                          const ParameterLayout& layout,
                                          double null_space_tolerance = 1e-12,
                                          bool* rank_deficient = nullptr);

}  // namespace eocal::calib
