// The calibration as one Ceres problem: a block of the free sensor terms,
// one residual per sighting (sighting_residual.h), a weak default prior.
// Built once and reused for the solve, the outlier rounds, the residuals,
// the information and the covariance, so that no round or evaluation pays
// for building a problem again.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/calib/residuals/sighting_residual.h"

namespace eocal::calib {

enum class Loss {
  kNone,    ///< plain least squares
  kHuber,   ///< quadratic up to the scale, linear beyond
  kCauchy,  ///< quadratic up to the scale, logarithmic beyond: far outliers count for ~nothing
};

/// "none", "huber", "cauchy".
const char* LossName(Loss loss);

struct BundleOptions {
  Loss loss = Loss::kHuber;
  /// Scale of the robust loss, on the norm of the whitened 3-D residual
  /// (dimensionless, in standard deviations). Ceres' HuberLoss(a) and
  /// CauchyLoss(a) take it as the threshold on the norm, not its square.
  /// 3.0: a clean sighting's whitened norm is below it 97 % of the time
  /// (chi-square, 3 degrees of freedom: P(chi2 < 9) = 0.971), so the loss
  /// leaves good data nearly untouched.
  double loss_scale = 3.0;
  /// A zero-mean normal prior (ceres::NormalPrior) on each free term with a
  /// standard deviation of this many of the term's characteristic sizes
  /// (geo::TermInfo::typical; 200 x 0.05 deg = 10 deg for an angle). It says
  /// nothing about any direction the data determine (an angle's prior
  /// information, 33 rad^-2, is ~1e-5 of theirs) but stops the solver
  /// drifting along one they do not, where the estimate then stays near
  /// zero, as the linear minimum-norm solution does. 0 disables it.
  double default_prior_sizes = 200;
  /// Iteration limit of the Levenberg-Marquardt solve.
  int max_iterations = 50;
  /// Ceres' initial trust region radius (Ceres' default is 1e4). The solve
  /// starts at the linear estimate and the problem is nearly linear, so a
  /// larger first region lets it take Gauss-Newton steps at once: with all
  /// 14 terms free, 1e4 takes 9 iterations where 1e5 takes 6
  /// (tests/bench/README.md). Much larger (1e8) lets the first step run far
  /// along a direction the flight does not determine (lever_arm_x_m against
  /// time_offset_s at one speed), which the regularising prior then has to
  /// pull back from a worse basin; 1e5 keeps that step bounded.
  double initial_trust_region_radius = 1e5;
  /// Called after each Levenberg-Marquardt iteration with its number and
  /// cost (for a progress line; none by default). It must not throw.
  std::function<void(int iteration, double cost)> on_iteration;
  /// Ceres' stopping tolerances: relative change of the cost, of the
  /// gradient, and of the step against the parameters. Steps below 1e-8 of
  /// the terms' size (~1e-10 rad) change nothing a user can see; stopping
  /// there also ends the slow drift along a direction the data does not
  /// determine.
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-8;
  /// Threads for the residual and Jacobian evaluations: Ceres' own, and
  /// eocal's passes over the sightings (which add up per chunk of a fixed
  /// size, in order, so that their sums do not depend on the count).
  int num_threads = 1;
};

/// What the information over the sensor terms leaves of an adjusted
/// target: its 3x3 information H_pp (sightings and survey prior) and its
/// cross term H_ps with the free terms (3 x K). The target's covariance is
/// H_pp^-1 + H_pp^-1 H_ps C H_ps^T H_pp^-1 for C the terms' covariance.
struct TargetInformation {
  Eigen::Matrix3d h_pp = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd h_ps;
};

/// The covariance (m^2, east-north-up) of an adjusted target's offset, from
/// its information and the free terms' covariance `terms_covariance`.
Eigen::Matrix3d TargetCovariance(const TargetInformation& target, const Eigen::MatrixXd& terms_covariance);

/// What one Ceres solve did.
struct BundleSolveReport {
  bool usable = false;     ///< Ceres' IsSolutionUsable(), and everything finite
  bool converged = false;  ///< stopped by a tolerance, not by the iteration limit
  int iterations = 0;
  std::string brief_report;
};

/// What every bundle over the same sightings shares, computed once: each
/// sighting's geometry (geo::GeometryOf), the square-root information W
/// of its covariance S (W = L^-1 with L L^T = S, lower triangular, so that
/// W^T W = S^-1), its target; the targets' frames. A solve, its model check and an evaluation
/// at another estimate then cost no second pass over the sightings' trigonometry.
struct WhitenedSightings {
  std::vector<geo::SightingGeometry<double>> geometry;
  std::vector<Eigen::Matrix3d> sqrt_information;
  std::vector<int> target;
  std::vector<TargetFrame> frames;
  /// Per target: the survey's 1-sigma per axis (m). A target with one > 0
  /// is adjusted by the bundle (a block of its east-north-up offset with a
  /// Gaussian prior of this sigma, shared by all its sightings); 0 is fixed.
  std::vector<double> target_sigma_m;
  /// Per target: a tie target (Target::tie), adjusted with no prior:
  /// its position comes from its sightings alone.
  std::vector<char> target_is_tie;
  bool has_motion = false;
  /// Why they cannot be whitened (a singular covariance, naming the
  /// sighting's line); empty when they can.
  std::string failure;
  std::size_t size() const { return target.size(); }
};

/// Prepares the observations of `problem` with their covariances
/// (SightingCovariances), over `threads` threads.
std::shared_ptr<const WhitenedSightings> WhitenSightings(const CalibrationProblem& problem,
                                                         const std::vector<Eigen::Matrix3d>& covariances,
                                                         int threads = 1);

class Bundle {
 public:
  /// One residual per prepared sighting; the free terms of `config` start
  /// at its values. `config` need not outlive the bundle.
  Bundle(std::shared_ptr<const WhitenedSightings> sightings, const SensorConfig& config,
         const BundleOptions& options = {});
  /// As above, preparing the observations of `problem` with `covariances`.
  Bundle(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
         const SensorConfig& config, const BundleOptions& options = {});
  ~Bundle();
  Bundle(const Bundle&) = delete;
  Bundle& operator=(const Bundle&) = delete;

  /// Why the bundle cannot be solved (a covariance that cannot be whitened,
  /// naming the sighting's line); empty when it can.
  /// (The sightings it was built on: shared with other bundles over them.)
  const std::shared_ptr<const WhitenedSightings>& sightings() const { return sightings_; }
  const std::string& failure() const { return failure_; }

  const ParameterLayout& layout() const { return sensor_.layout; }
  std::size_t num_observations() const { return sightings_->size(); }
  const BundleOptions& options() const { return options_; }

  /// Every term: the held values with the free ones' current values.
  geo::SensorVector values() const;
  /// Sets the free terms from `values` (held ones are kept as configured).
  void SetValues(const geo::SensorVector& values);

  /// The targets the bundle adjusts (a survey sigma > 0 or a tie target,
  /// and at least one sighting), as indices into the sightings' frames, in
  /// target order.
  const std::vector<int>& adjusted_targets() const { return adjusted_targets_; }
  /// Their east-north-up offsets from the surveyed (a tie target: the
  /// placed) positions (m), three per adjusted target in that order; zero at
  /// the start.
  const std::vector<double>& offsets() const { return offsets_; }
  void SetOffsets(const std::vector<double>& offsets);

  /// Leaves the observations marked true out of the solve (and nothing
  /// else) until the next call; none at the start. Their residuals stay in
  /// the problem, reading zero (SightingCost): nothing is rebuilt.
  void SetExcluded(const std::vector<bool>& excluded);
  std::vector<bool> excluded() const { return std::vector<bool>(excluded_.begin(), excluded_.end()); }

  /// The information of the priors on the free terms (1 / internal unit^2):
  /// the user's (SensorConfig::prior) on the terms it covers, the default
  /// (BundleOptions::default_prior_sizes) on the others.
  const Eigen::MatrixXd& prior_information() const { return prior_information_; }

  /// Levenberg-Marquardt from the current values, over the observations
  /// not excluded, with the loss and the priors.
  BundleSolveReport Solve();

  /// Every observation's squared whitened residual |r|^2 (its chi-square,
  /// 3 dof) and its residual in metres east, north, up (W^-1 r), at the
  /// current values.
  void Evaluate(std::vector<double>& whitened_squared, std::vector<Eigen::Vector3d>& enu_m) const;

  /// The information over the free terms from the observations marked in
  /// `use`: sum_i w_i J_i^T J_i of the whitened Jacobians at the current
  /// values, with w_i = rho'(|r_i|^2) of the loss when `with_loss` (the
  /// Jacobian Ceres solves with: for Huber and Cauchy rho'' <= 0, so Ceres'
  /// correction is the plain sqrt(rho') scaling) and 1 otherwise, plus the
  /// default prior's information when `with_prior`. (1 / internal unit^2.)
  Eigen::MatrixXd Information(const std::vector<bool>& use, bool with_loss, bool with_prior) const;

  /// The plain normal equations over the observations marked in `use`, at
  /// the current values: `information` = sum_i J_i^T J_i and `gradient` =
  /// sum_i J_i^T r_i of the whitened residuals and Jacobians, no loss and no
  /// prior (what the model check's score test is made of).
  void NormalEquations(const std::vector<bool>& use, Eigen::MatrixXd& information,
                       Eigen::VectorXd& gradient) const;

  /// One of several informations wanted from one pass over the Jacobians.
  /// With adjusted targets every information is reduced to the free terms
  /// (the Schur complement of the targets' blocks, their survey priors
  /// included): its inverse is the terms' covariance marginal over every
  /// target. A tie target none of whose sightings is used contributes
  /// nothing (its TargetInformation stays zero).
  struct InformationRequest {
    const std::vector<bool>* use = nullptr;  ///< the observations to sum
    bool with_loss = false, with_prior = false;
    /// When not null: what each adjusted target keeps (adjusted_targets() order).
    std::vector<TargetInformation>* targets = nullptr;
  };
  /// The informations of `requests`, each as Information() computes it,
  /// evaluating every Jacobian once.
  std::vector<Eigen::MatrixXd> Informations(const std::vector<InformationRequest>& requests) const;

 private:
  void BuildCeresProblem();
  // The sightings in the order their costs are stored and given to Ceres:
  // grouped by adjusted target, each target's in file order (Ceres orders
  // the residuals of a Schur solve by target anyway; storing them so keeps
  // its evaluation's memory access sequential, whatever the file's order).
  std::vector<std::size_t> GroupedByAdjustedTarget(std::size_t n) const;
  std::vector<std::size_t> grouped_order_;
  // Sighting i's cost and its parameter blocks at the current values.
  const SightingCost& CostOf(std::size_t i) const { return *cost_of_[i]; }
  void ParametersOf(std::size_t i, const double* parameters[2]) const;
  // Sums of one pass over the Jacobians, reduced to the free terms when
  // targets are adjusted; `gradients` (optional) the J^T r alike.
  struct PassRequest {
    const std::vector<bool>* use;
    bool with_loss;
    bool want_gradient;
  };
  void Pass(const std::vector<PassRequest>& requests, std::vector<Eigen::MatrixXd>& informations,
            std::vector<Eigen::VectorXd>& gradients, std::vector<std::vector<TargetInformation>>& targets) const;

  BundleOptions options_;
  std::shared_ptr<const WhitenedSightings> sightings_;
  SensorBlock sensor_;
  Eigen::VectorXd free_;  // the free block Ceres holds
  std::vector<int> adjusted_targets_;
  std::vector<int> adjusted_index_;   // per target: its index in adjusted_targets_, or -1
  std::vector<double> offsets_;       // 3 per adjusted target: the blocks Ceres holds
  std::vector<std::unique_ptr<ceres::CostFunction>> offset_priors_;
  std::unique_ptr<SightingCosts> costs_;           // sightings of fixed targets
  std::unique_ptr<SightingCosts> adjusted_costs_;  // sightings of adjusted targets
  std::vector<const SightingCost*> cost_of_;      // per sighting
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::CostFunction> prior_;
  Eigen::MatrixXd prior_information_;  // of the default and the user's priors, over the free terms
  std::vector<char> excluded_;  // read by the costs: char, not vector<bool>'s bits
  std::unique_ptr<ceres::Problem> ceres_problem_;  // built on the first Solve
  std::string failure_;
};

}  // namespace eocal::calib
