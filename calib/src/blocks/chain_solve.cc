// The bundle's own solve when the noise has a part correlated in time and
// the targets are few: Gauss-Newton on the terms and the targets with the
// chain of POS error states eliminated exactly at every step. The residuals
// are linear in the states, so the reduced system's gradient is the profile
// objective's whatever the states' values (they are never held: variable
// projection), and each step costs one pass over the observations and one
// time-ordered elimination (chain_elimination.cc): linear in the flight,
// where Ceres' sparse factorisation of every state each iteration was
// ten times the white solve's time and most of its memory.
//
// Robustness: each observation is reweighted by the loss's rho' of its
// decorrelated residual's chi-square (iteratively reweighted least
// squares on what the outlier test sees); a step is taken when it lowers the
// robust cost of the decorrelated residuals with every prior, halved until
// it does.
#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <string>

#include "chain_elimination.h"
#include "eocal/calib/blocks/bundle.h"
#include "parallel.h"

namespace eocal::calib {

bool Bundle::SolvesChainItself() const {
  return has_chain() && options_.eliminate_chain_in_time_order &&
         sensor_.layout.size() + 3 * static_cast<int>(adjusted_targets_.size()) <= kLargestBorderForBandedChain;
}

std::size_t Bundle::ChainRowStride() const { return 3 + 3 * static_cast<std::size_t>(sensor_.layout.size()) + 9; }

void Bundle::EvaluateChainRows(const std::vector<char>& wanted, std::vector<double>& buffer) const {
  const std::size_t n = num_observations(), stride = ChainRowStride();
  const int k = sensor_.layout.size();
  buffer.assign(stride * n, 0.0);
  internal::ForEachChunk(n, options_.num_threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      if (!wanted[i]) continue;
      double* r = buffer.data() + stride * i;
      const double* parameters[2];
      ParametersOf(i, parameters);
      double* jacobians[] = {r + 3, parameters[1] != nullptr ? r + 3 + 3 * k : nullptr};
      CostOf(i).EvaluateAlways(parameters, r, jacobians);
    }
  });
}

std::vector<ChainedRows> Bundle::ChainRowsOf(const std::vector<double>& buffer, const std::vector<char>& use,
                                             const std::vector<double>& weights) const {
  const std::size_t stride = ChainRowStride();
  const int k = sensor_.layout.size();
  std::vector<ChainedRows> rows;
  for (std::size_t i = 0; i < use.size(); ++i) {
    if (!use[i]) continue;
    const double* r = buffer.data() + stride * i;
    const int a = adjusted_index_[observations_->target[i]];
    rows.push_back({{CostOf(i).rows(), r, r + 3, a >= 0 ? r + 3 + 3 * k : nullptr, a}, weights[i], i});
  }
  return rows;
}

std::vector<double> Bundle::InnovationChiSquares() const {
  std::vector<double> chi_square;
  std::vector<Eigen::Vector3d> error_m;
  Evaluate(chi_square, error_m);
  return chi_square;
}

// The same from rows EvaluateChainRows has just computed.
std::vector<double> Bundle::InnovationChiSquaresOf(const std::vector<double>& buffer) const {
  const std::size_t n = num_observations(), stride = ChainRowStride();
  std::vector<double> residuals(3 * n);
  std::vector<int> rows(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int r = 0; r < 3; ++r) residuals[3 * i + r] = buffer[stride * i + r];
    rows[i] = CostOf(i).rows();
  }
  return Innovations(observations_->correlated, rows, residuals, excluded_);
}

std::vector<double> Bundle::LossWeights(const std::vector<double>& chi_square) const {
  std::vector<double> w(chi_square.size(), 1.0);
  if (!loss_) return w;
  for (std::size_t i = 0; i < w.size(); ++i) {
    double rho[3];
    loss_->Evaluate(chi_square[i], rho);
    w[i] = rho[1];
  }
  return w;
}

double Bundle::ChainCost(const std::vector<double>& chi_square) const {
  double cost = 0;
  for (std::size_t i = 0; i < chi_square.size(); ++i) {
    if (excluded_[i]) continue;
    double rho[3] = {chi_square[i], 1, 0};
    if (loss_) loss_->Evaluate(chi_square[i], rho);
    cost += rho[0];
  }
  for (std::size_t a = 0; a < adjusted_targets_.size(); ++a) {
    const double sigma = block_priors_[a].sigma_m;
    if (sigma > 0) cost += Eigen::Map<const Eigen::Vector3d>(offsets_.data() + 3 * a).squaredNorm() / (sigma * sigma);
  }
  if (prior_cost_) cost += (prior_.sqrt_information * (free_ - prior_.mean)).squaredNorm();
  return 0.5 * cost;  // Ceres' convention
}

BundleSolveReport Bundle::SolveWithChain() {
  BundleSolveReport report;
  const int k = sensor_.layout.size();
  const std::size_t n = num_observations(), targets = adjusted_targets_.size();
  std::vector<char> use(n);
  for (std::size_t i = 0; i < n; ++i) use[i] = excluded_[i] ? 0 : 1;
  // The rows at the current values, and their innovations: each trial's
  // evaluation is the next step's when it is taken.
  std::vector<double> buffer, trial_buffer;
  EvaluateChainRows(use, buffer);
  std::vector<double> chi_square = InnovationChiSquaresOf(buffer);
  double cost = ChainCost(chi_square);
  const double initial_cost = cost;
  bool converged = false;
  int iteration = 0;
  for (; iteration < options_.max_iterations && std::isfinite(cost) && !converged; ++iteration) {
    internal::ChainBorder border = internal::EliminateChainToBorder(
        k, ChainRowsOf(buffer, use, LossWeights(chi_square)), observations_->correlated, block_priors_, offsets_,
        true, options_.num_threads);
    if (prior_cost_) {
      border.h.topLeftCorner(k, k) += prior_.information;
      border.g.head(k) += prior_.information * (free_ - prior_.mean);
    }
    const Eigen::VectorXd step = -border.h.ldlt().solve(border.g);
    if (!step.allFinite()) break;
    const Eigen::VectorXd free_before = free_;
    const std::vector<double> offsets_before = offsets_;
    bool taken = false;
    for (double scale = 1; scale > 1e-3 && !taken; scale *= 0.5) {
      free_ = free_before + scale * step.head(k);
      for (std::size_t j = 0; j < 3 * targets; ++j) offsets_[j] = offsets_before[j] + scale * step[k + j];
      EvaluateChainRows(use, trial_buffer);
      std::vector<double> trial = InnovationChiSquaresOf(trial_buffer);
      const double trial_cost = ChainCost(trial);
      if (std::isfinite(trial_cost) && trial_cost <= cost) {
        taken = true;
        converged = cost - trial_cost <= options_.function_tolerance * cost ||
                    (scale * step).norm() <= options_.parameter_tolerance * (free_before.norm() + options_.parameter_tolerance);
        cost = trial_cost;
        chi_square.swap(trial);
        buffer.swap(trial_buffer);
      }
    }
    if (!taken) {  // no step lowers the cost: this is the minimum as far as it can be found
      free_ = free_before;
      offsets_ = offsets_before;
      converged = true;
    }
    if (options_.on_iteration) options_.on_iteration(iteration, cost);
  }
  report.iterations = iteration;
  report.usable = std::isfinite(cost) && free_.allFinite();
  report.converged = report.usable && converged;
  char text[200];
  std::snprintf(text, sizeof text,
                "Gauss-Newton with the POS error states eliminated: %d iterations, cost %.6e -> %.6e, %s", iteration,
                initial_cost, cost, report.converged ? "converged" : "not converged");
  report.brief_report = text;
  return report;
}

}  // namespace eocal::calib
