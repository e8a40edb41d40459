// The calibration as one Ceres problem of blocks: the sensor block (the
// free terms, blocks/sensor_block.h) with its priors, a block per adjusted
// target (blocks/target_block.h) with its prior, and one residual per
// observation of whatever kind (residuals/observation_cost.h). Built once
// and reused for the solve, the outlier rounds, the residuals, the
// information and the covariance, so that no round or evaluation pays for
// building a problem again.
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

#include "eocal/calib/blocks/pos_error_chain.h"
#include "eocal/calib/blocks/reduced_system.h"
#include "eocal/calib/blocks/sensor_block.h"
#include "eocal/calib/blocks/target_block.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/residuals/observation_cost.h"
#include "eocal/calib/residuals/prepared_observations.h"
#include "eocal/calib/sensor_config.h"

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
  /// Scale of the robust loss, on the norm of the whitened residual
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
  /// With a chain of POS error states (noise correlated in time) and at
  /// most kLargestBorderForBandedChain terms and target coordinates, the
  /// bundle solves itself, eliminating the chain in time order at every
  /// step (linear in the flight); beyond that, or with this false, Ceres
  /// solves the whole sparse problem (the states as parameter blocks).
  bool eliminate_chain_in_time_order = true;
  /// Threads for the residual and Jacobian evaluations: Ceres' own, and
  /// eocal's passes over the observations (which add up per chunk of a
  /// fixed size, in order, so that their sums do not depend on the count).
  int num_threads = 1;
};

/// What one Ceres solve did.
struct BundleSolveReport {
  bool usable = false;     ///< Ceres' IsSolutionUsable(), and everything finite
  bool converged = false;  ///< stopped by a tolerance, not by the iteration limit
  int iterations = 0;
  std::string brief_report;
};

class Bundle {
 public:
  /// One residual per prepared observation; the free terms of `config`
  /// start at its values. `config` need not outlive the bundle.
  Bundle(std::shared_ptr<const PreparedObservations> observations, const SensorConfig& config,
         const BundleOptions& options = {});
  /// As above, preparing the observations of `problem` with `covariances`
  /// (ObservationCovariances).
  Bundle(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
         const SensorConfig& config, const BundleOptions& options = {});
  ~Bundle();
  Bundle(const Bundle&) = delete;
  Bundle& operator=(const Bundle&) = delete;

  /// The observations it was built on (shared with other bundles over them).
  const std::shared_ptr<const PreparedObservations>& observations() const { return observations_; }
  /// Why the bundle cannot be solved (a covariance that cannot be whitened,
  /// naming the observation's line); empty when it can.
  const std::string& failure() const { return failure_; }

  const ParameterLayout& layout() const { return sensor_.layout; }
  std::size_t num_observations() const { return observations_->size(); }
  const BundleOptions& options() const { return options_; }

  /// Every term: the held values with the free ones' current values.
  geo::SensorVector values() const;
  /// Sets the free terms from `values` (held ones are kept as configured).
  void SetValues(const geo::SensorVector& values);

  /// The targets the bundle adjusts (surveyed with a sigma or a tie target,
  /// and with at least one observation), as indices into the observations'
  /// frames, in target order: the target blocks.
  const std::vector<int>& adjusted_targets() const { return adjusted_targets_; }
  /// Their east-north-up offsets from the surveyed (a tie target: the
  /// placed) positions (m), three per adjusted target in that order; zero at
  /// the start.
  const std::vector<double>& offsets() const { return offsets_; }
  void SetOffsets(const std::vector<double>& offsets);
  /// The parameters a block of the target takes from the degrees of
  /// freedom of the fit: 3 for a tie target (its coordinates are fitted to
  /// its observations alone), 0 for a surveyed one (its prior is one more
  /// observation of its three coordinates).
  static int DegreesOfFreedomTaken(TargetBlockKind kind) { return kind == TargetBlockKind::kTie ? 3 : 0; }

  /// Leaves the observations marked true out of the solve (and nothing
  /// else) until the next call; none at the start. Their residuals stay in
  /// the problem, reading zero (ObservationCost): nothing is rebuilt.
  void SetExcluded(const std::vector<bool>& excluded);
  std::vector<bool> excluded() const { return std::vector<bool>(excluded_.begin(), excluded_.end()); }

  /// The information of the priors on the free terms (1 / internal unit^2):
  /// the user's (SensorConfig::prior) on the terms it covers, the default
  /// (BundleOptions::default_prior_sizes) on the others.
  const Eigen::MatrixXd& prior_information() const { return prior_.information; }

  /// Levenberg-Marquardt from the current values, over the observations
  /// not excluded, with the loss and the priors.
  BundleSolveReport Solve();

  /// Every observation's squared whitened residual |r|^2 (its chi-square,
  /// as many degrees of freedom as the kind has rows) and its error in
  /// metres (W^-1 r; east, north, up for a ranged sighting; rows past the
  /// kind's zero), at the current values.
  ///
  /// With noise correlated in time, whitened_squared is each observation's
  /// decorrelated residual's (its innovation's: blocks/pos_error_chain.h).
  /// With `decorrelated`, also each observation's decorrelated residual
  /// (the whitened one without a chain, the whitened innovation with one;
  /// rows past the kind's zero): independent unit normals under the model.
  void Evaluate(std::vector<double>& whitened_squared, std::vector<Eigen::Vector3d>& error_m,
                std::vector<Eigen::Vector3d>* decorrelated = nullptr) const;

  /// One observation's error and its derivatives at the current values in
  /// its kind's units, not whitened (W^-1 of the whitened rows): what a
  /// variance component estimate (estimators/noise_components.h) weighs
  /// afresh under each trial noise.
  struct Linearisation {
    int rows = 3;
    Eigen::Vector3d error = Eigen::Vector3d::Zero();  ///< rows past the kind's zero
    Eigen::MatrixXd sensor_jacobian;                  ///< 3 x K (rows past the kind's zero)
    Eigen::Matrix3d target_jacobian = Eigen::Matrix3d::Zero();  ///< zero when the target is fixed
    int block = -1;  ///< the adjusted target's block (adjusted_targets() order), or -1
  };
  /// The linearisation of each observation marked in `use`, in observation
  /// order.
  std::vector<Linearisation> Linearise(const std::vector<bool>& use) const;

  /// The information over the free terms from the observations marked in
  /// `use`: sum_i w_i J_i^T J_i of the whitened Jacobians at the current
  /// values, with w_i = rho'(|r_i|^2) of the loss when `with_loss` (the
  /// Jacobian Ceres solves with: for Huber and Cauchy rho'' <= 0, so Ceres'
  /// correction is the plain sqrt(rho') scaling) and 1 otherwise, plus the
  /// priors' information when `with_prior`, reduced to the free terms
  /// (blocks/reduced_system.h). (1 / internal unit^2.)
  Eigen::MatrixXd Information(const std::vector<bool>& use, bool with_loss, bool with_prior) const;

  /// The plain normal equations over the observations marked in `use`, at
  /// the current values: `information` = sum_i J_i^T J_i and `gradient` =
  /// sum_i J_i^T r_i of the whitened residuals and Jacobians, no loss and no
  /// prior on the terms, reduced to the free terms (what the model check's
  /// score test is made of).
  void NormalEquations(const std::vector<bool>& use, Eigen::MatrixXd& information,
                       Eigen::VectorXd& gradient) const;

  /// One of several informations wanted from one pass over the Jacobians.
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
  void MakeTargetBlocks();
  void MakeCosts();
  void BuildCeresProblem();
  // Observation i's cost and its parameter blocks at the current values.
  const ObservationCost& CostOf(std::size_t i) const { return *cost_of_[i]; }
  void ParametersOf(std::size_t i, const double* parameters[2]) const;
  // The sums of one pass over the Jacobians, one per request, reduced.
  struct PassRequest {
    const std::vector<bool>* use;
    bool with_loss;
    bool want_gradient;
    bool want_targets = false;
  };
  std::vector<ReducedSystem> Pass(const std::vector<PassRequest>& requests) const;
  // The same with the chain of POS error states eliminated too.
  std::vector<ReducedSystem> ChainPass(const std::vector<PassRequest>& requests) const;
  bool has_chain() const { return !observations_->correlated.empty(); }
  void MakeChainCosts();
  void AddChainToCeresProblem();
  // With a chain and few target blocks: Gauss-Newton on the terms and the
  // targets with the states eliminated exactly at every step (the residuals
  // are linear in them), robust by reweighting each observation by the
  // loss of its decorrelated residual (blocks/chain_solve.cc).
  BundleSolveReport SolveWithChain();
  bool SolvesChainItself() const;
  // Each wanted observation's whitened residual and Jacobians (terms, then
  // target) at the current values, `ChainRowStride()` doubles apart.
  std::size_t ChainRowStride() const;
  void EvaluateChainRows(const std::vector<char>& wanted, std::vector<double>& buffer) const;
  std::vector<ChainedRows> ChainRowsOf(const std::vector<double>& buffer, const std::vector<char>& use,
                                       const std::vector<double>& weights) const;
  // The innovations' chi-square per observation at the current values, and
  // the robust cost of them with every prior.
  std::vector<double> InnovationChiSquares() const;
  std::vector<double> InnovationChiSquaresOf(const std::vector<double>& rows_buffer) const;
  double ChainCost(const std::vector<double>& chi_square) const;
  std::vector<double> LossWeights(const std::vector<double>& chi_square) const;
  // The observations in the order their costs are stored and given to
  // Ceres: grouped by adjusted target, each target's in file order (Ceres
  // orders the residuals of a Schur solve by target anyway; storing them so
  // keeps its evaluation's memory access sequential, whatever the file's
  // order).
  std::vector<std::size_t> GroupedByAdjustedTarget() const;

  BundleOptions options_;
  std::shared_ptr<const PreparedObservations> observations_;
  SensorBlock sensor_;
  SensorPrior prior_;
  Eigen::VectorXd free_;  // the sensor block Ceres holds
  std::vector<int> adjusted_targets_;
  std::vector<int> adjusted_index_;   // per target: its index in adjusted_targets_, or -1
  std::vector<BlockPrior> block_priors_;  // per adjusted target
  std::vector<double> offsets_;       // 3 per adjusted target: the blocks Ceres holds
  std::vector<std::unique_ptr<ceres::CostFunction>> offset_priors_;
  std::vector<std::unique_ptr<ObservationCosts>> costs_;  // one store per kind and fixed / adjusted target
  std::vector<const ObservationCost*> cost_of_;          // per observation
  std::vector<std::size_t> grouped_order_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::CostFunction> prior_cost_;
  // The chain of POS error states (blocks/pos_error_chain.h), when the
  // noise has a part correlated in time: c per knot, zero at the start;
  // each observation's cost with its knot's state, and the chain's priors.
  std::vector<double> states_;
  std::vector<std::unique_ptr<ceres::CostFunction>> chained_costs_;  // per observation
  std::vector<std::unique_ptr<ceres::CostFunction>> chain_priors_;   // per knot
  std::vector<char> excluded_;  // read by the costs: char, not vector<bool>'s bits
  std::unique_ptr<ceres::Problem> ceres_problem_;  // built on the first Solve
  std::string failure_;
};

}  // namespace eocal::calib
