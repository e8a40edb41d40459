// The information path, written once over the blocks: the whitened normal
// equations of a set of observations, summed over their rows, with every
// target block eliminated (Schur complement, the block's prior included)
// so that what is left is over the sensor block alone. The covariance, the
// observability analysis, the model check, the Fisher information and the
// plan all come from it; each observation kind hands it rows, and nothing
// here knows the kind.
//
//   H_ss = sum w J_s^T J_s,  H_ps = sum w J_p^T J_s,  H_pp = sum w J_p^T J_p + prior,
//   g_s  = sum w J_s^T r,    g_p  = sum w J_p^T r + prior's,
//   S = H_ss - sum_p H_ps^T H_pp^-1 H_ps,   g = g_s - sum_p H_ps^T H_pp^-1 g_p
//
// (J_s the rows' Jacobian with respect to the K free terms, J_p with
// respect to the observation's target block, w the loss's weight). S^-1 is
// the terms' covariance marginal over every target (what COLMAP's
// bundle-adjustment covariance does for its points); a target's is
// TargetCovariance (blocks/target_block.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <unordered_map>
#include <vector>

#include "eocal/calib/blocks/target_block.h"
#include "eocal/geo/sensor_model.h"

namespace eocal::calib {

/// One observation's whitened rows, as a pass hands them to the sums.
/// `rows` is at most 3; the Jacobians are row-major.
struct WhitenedRows {
  int rows = 3;
  const double* residual = nullptr;         ///< rows
  const double* sensor_jacobian = nullptr;  ///< rows x K
  const double* target_jacobian = nullptr;  ///< rows x 3; null when the target is fixed
  int block = -1;                           ///< the adjusted target's block, or -1
};

/// The sums of some observations (a chunk's, or all of them), over the
/// sensor block and per target block touched.
class NormalEquationSums {
 public:
  NormalEquationSums(int free_terms, bool with_gradient);
  /// Adds the rows of one observation with weight `w`.
  void Add(const WhitenedRows& rows, double w);
  /// Adds `other`'s sums (of observations after these: call in order, so
  /// that the totals do not depend on how the observations were chunked
  /// over threads).
  void Merge(const NormalEquationSums& other);

  struct BlockSums {
    Eigen::Matrix3d h_pp = Eigen::Matrix3d::Zero();
    Eigen::MatrixXd h_ps;
    Eigen::Vector3d g_p = Eigen::Vector3d::Zero();
  };
  int free_terms() const { return k_; }
  bool with_gradient() const { return with_gradient_; }
  const Eigen::MatrixXd& h_ss() const { return h_ss_; }  ///< upper triangle
  const Eigen::VectorXd& g_s() const { return g_s_; }
  /// The blocks touched, in the order first met, and their sums.
  const std::vector<int>& blocks() const { return blocks_; }
  const std::vector<BlockSums>& block_sums() const { return block_sums_; }

 private:
  template <int kRows>
  void AddRows(const WhitenedRows& rows, double w);
  BlockSums& Of(int block);

  int k_;
  bool with_gradient_;
  Eigen::MatrixXd h_ss_;
  Eigen::VectorXd g_s_;
  std::vector<int> blocks_;
  std::vector<BlockSums> block_sums_;
  // A chunk's observations are mostly of a few targets in runs (a tracker
  // holds one target, then the next), so the last one is remembered and a
  // short list searched; past 16 targets (observations of many tie targets
  // interleaved) a hash map finds the slot.
  std::unordered_map<int, int> slot_of_;
  int last_ = -1, last_slot_ = -1;
};

/// A target block's prior: information I / sigma^2 around zero offset
/// (kSurveyed), or none (kTie).
struct BlockPrior {
  double sigma_m = 0;  ///< 0: no prior
};

/// The normal equations reduced to the sensor block.
struct ReducedSystem {
  Eigen::MatrixXd information;  ///< S, K x K, symmetric
  Eigen::VectorXd gradient;     ///< g, K (zero unless the sums had the gradient)
  /// Per target block: what S keeps of it (zero for a tie target none of
  /// whose observations was summed).
  std::vector<TargetInformation> targets;
};

/// Eliminates every target block of `sums` (all the observations' sums),
/// each with its prior (`priors`, one per block) and, for the gradient,
/// the block's present offset (`offsets`, three per block, east-north-up m).
ReducedSystem Reduce(const NormalEquationSums& sums, const std::vector<BlockPrior>& priors,
                     const std::vector<double>& offsets);

}  // namespace eocal::calib
