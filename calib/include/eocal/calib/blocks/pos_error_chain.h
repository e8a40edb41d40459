// The chain of POS error states in time: the parameter-block kind that
// makes a solve honest when the POS's errors are correlated in time
// (residuals/correlated_errors.h has the model). The states are estimated
// with the calibration (the generalised least-squares / MAP estimate: the
// chain's priors are exactly the Gauss-Markov covariance) and eliminated
// wherever an information is computed, so that everything over the sensor
// terms is marginal over them:
//
//   - ChainedObservationCost: an observation's residual with its knot's
//     state, r_i - M_i u(t_i);
//   - GaussMarkovStepCost: the prior of a state given the one before,
//     (u_k - a u_{k-1}) / sqrt(1 - a^2) per quantity (and N(0, I) for the
//     first: ceres::NormalPrior);
//   - Innovations: the decorrelated residuals (what the outlier test, the
//     variance factor and the residual check see): each observation's
//     residual less what the observations before it in time predict of its
//     POS error, whitened by its innovation covariance, a Kalman filter
//     over the knots. Their squares sum to r^T Sigma^-1 r, Sigma the
//     residuals' whole covariance (white and correlated);
//   - ReduceWithChain: the normal equations over the sensor block with
//     every target block and every state eliminated (a sparse Cholesky
//     factorisation of their joint information), as Reduce is without a chain.
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "eocal/calib/blocks/reduced_system.h"
#include "eocal/calib/residuals/correlated_errors.h"
#include "eocal/calib/residuals/observation_cost.h"

namespace eocal::calib {

/// Observation `index`'s cost (`inner`, which must outlive it) with its
/// knot's state block (size c) last: r - M u, Jacobian -M. Zero, as the
/// inner cost is, while the observation is excluded.
class ChainedObservationCost : public ceres::CostFunction {
 public:
  ChainedObservationCost(const ObservationCost* inner, const CorrelatedErrors* chain, std::size_t index,
                         const std::vector<char>* excluded);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const ObservationCost* inner_;
  const double* effect_;
  int size_;
  int inner_blocks_;
  const std::vector<char>* excluded_;
  std::size_t index_;
};

/// The prior of knot k's state given knot k-1's (parameter blocks: u_{k-1},
/// u_k), from the chain's decays.
class GaussMarkovStepCost : public ceres::CostFunction {
 public:
  GaussMarkovStepCost(const CorrelatedErrors& chain, std::size_t knot);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::vector<double> decay_, scale_;  // a_q and 1 / sqrt(1 - a_q^2)
};

/// The innovations' squared norms (chi-square, the kind's rows of degrees
/// of freedom), per observation, from each observation's whitened residual
/// r_i (three per observation, rows past its kind's zero) before its state.
/// An observation marked in `excluded` gets its innovation against the
/// others but does not inform the filter.
/// With `decorrelated`, also each innovation whitened by its covariance
/// (L^-1 y, L L^T its covariance; three per observation, rows past its
/// kind's zero): under the model independent unit normals from one
/// observation to the next.
std::vector<double> Innovations(const CorrelatedErrors& chain, const std::vector<int>& rows,
                                const std::vector<double>& residuals, const std::vector<char>& excluded,
                                std::vector<double>* decorrelated = nullptr);

/// One observation's whitened rows for ReduceWithChain, with its weight.
struct ChainedRows {
  WhitenedRows rows;
  double weight = 1;
  std::size_t observation = 0;
};

/// The normal equations of `observations` (their whitened rows before
/// their states, with weights), with the target blocks (`priors`, the
/// present `offsets` as Reduce takes them; `num_blocks` of them) and the
/// chain's states eliminated. With `want_targets`, what the reduced system
/// keeps of each target block (TargetInformation: H_pp is the inverse of
/// the block's covariance given the terms, from the joint factorisation;
/// zero for a tie target none of whose observations is given).
///
/// How: with few target blocks (at most kLargestBorderForBandedChain
/// terms and target coordinates together) the states are eliminated by a
/// block-tridiagonal Cholesky factorisation in time order, the terms and
/// the targets a dense border (time and memory linear in the knots; with
/// `threads` > 1 the next knots' observations are gathered while these are
/// eliminated, the result the same on any count); with
/// more (a flight of many tie targets) by a sparse LDLT of the states and
/// the targets together (Eigen's, with a fill-reducing ordering).
enum class ChainElimination { kAutomatic, kBanded, kSparse };
inline constexpr int kLargestBorderForBandedChain = 64;

ReducedSystem ReduceWithChain(int free_terms, const std::vector<ChainedRows>& observations,
                              const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                              const std::vector<double>& offsets, bool with_gradient, bool want_targets,
                              ChainElimination how = ChainElimination::kAutomatic, int threads = 1);

}  // namespace eocal::calib
