#include "eocal/calib/blocks/pos_error_chain.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "chain_elimination.h"

namespace eocal::calib {

ChainedObservationCost::ChainedObservationCost(const ObservationCost* inner, const CorrelatedErrors* chain,
                                               std::size_t index, const std::vector<char>* excluded)
    : inner_(inner),
      effect_(chain->EffectOf(index)),
      size_(chain->size()),
      inner_blocks_(static_cast<int>(inner->parameter_block_sizes().size())),
      excluded_(excluded),
      index_(index) {
  set_num_residuals(inner->num_residuals());
  *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  mutable_parameter_block_sizes()->push_back(size_);
}

bool ChainedObservationCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (!inner_->Evaluate(parameters, residuals, jacobians)) return false;
  const bool excluded = excluded_ != nullptr && (*excluded_)[index_];
  const int rows = num_residuals();
  const double* u = parameters[inner_blocks_];
  if (!excluded) {
    for (int r = 0; r < rows; ++r) {
      for (int q = 0; q < size_; ++q) residuals[r] -= effect_[r * size_ + q] * u[q];
    }
  }
  if (jacobians != nullptr && jacobians[inner_blocks_] != nullptr) {
    double* j = jacobians[inner_blocks_];
    for (int r = 0; r < rows; ++r) {
      for (int q = 0; q < size_; ++q) j[r * size_ + q] = excluded ? 0.0 : -effect_[r * size_ + q];
    }
  }
  return true;
}

GaussMarkovStepCost::GaussMarkovStepCost(const CorrelatedErrors& chain, std::size_t knot) {
  const int c = chain.size();
  for (int q = 0; q < c; ++q) {
    const double a = chain.Decay(knot, q);
    decay_.push_back(a);
    scale_.push_back(std::sqrt(chain.StepInformation(knot, q)));
  }
  set_num_residuals(c);
  mutable_parameter_block_sizes()->assign({c, c});
}

bool GaussMarkovStepCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const int c = num_residuals();
  const double* before = parameters[0];
  const double* now = parameters[1];
  for (int q = 0; q < c; ++q) residuals[q] = scale_[q] * (now[q] - decay_[q] * before[q]);
  if (jacobians == nullptr) return true;
  for (int b = 0; b < 2; ++b) {
    if (jacobians[b] == nullptr) continue;
    std::fill(jacobians[b], jacobians[b] + c * c, 0.0);
    for (int q = 0; q < c; ++q) jacobians[b][q * c + q] = b == 0 ? -scale_[q] * decay_[q] : scale_[q];
  }
  return true;
}

std::vector<double> Innovations(const CorrelatedErrors& chain, const std::vector<int>& rows,
                                const std::vector<double>& residuals, const std::vector<char>& excluded,
                                std::vector<double>* decorrelated) {
  // Fixed upper bounds on the sizes: no allocation per observation.
  constexpr int kMax = geo::kNumNoisy;
  using States = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
  using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
  using Effect = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMax>;
  using Gain = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, 3>;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int c = chain.size();
  std::vector<double> chi_square(rows.size(), 0.0);
  if (decorrelated != nullptr) decorrelated->assign(3 * rows.size(), 0.0);
  StateVector x = StateVector::Zero(c);      // the states' estimate given the observations before
  States p = States::Identity(c, c);         // and its covariance
  for (std::size_t k = 0; k < chain.num_knots(); ++k) {
    if (k > 0) {  // u_k = a u_{k-1} + sqrt(1 - a^2) w, per quantity
      StateVector a(c);
      for (int q = 0; q < c; ++q) a[q] = chain.Decay(k, q);
      x = a.cwiseProduct(x);
      p = a.asDiagonal() * p * a.asDiagonal();
      for (int q = 0; q < c; ++q) p(q, q) += 1 - a[q] * a[q];
    }
    for (std::size_t s = chain.knot_start[k]; s < chain.knot_start[k + 1]; ++s) {
      const std::size_t i = chain.by_knot[s];
      const int m = rows[i];
      const Effect effect = Eigen::Map<const RowMajor>(chain.EffectOf(i), 3, c).topRows(m);
      const RowVector y = Eigen::Map<const Eigen::VectorXd>(residuals.data() + 3 * i, m) - effect * x;
      // Products of a few rows and columns: coefficient-wise (lazyProduct).
      const Gain pe = p.lazyProduct(effect.transpose());  // c x m
      Rows s_cov = effect.lazyProduct(pe);
      s_cov.diagonal().array() += 1.0;
      const Eigen::LLT<Rows> llt(s_cov);
      chi_square[i] = y.dot(llt.solve(y));
      if (decorrelated != nullptr) {
        Eigen::Map<Eigen::VectorXd>(decorrelated->data() + 3 * i, m) = llt.matrixL().solve(y);
      }
      if (excluded[i]) continue;
      const Gain gain = llt.solve(pe.transpose()).transpose();  // c x m
      x += gain * y;
      p.noalias() -= gain.lazyProduct(pe.transpose());
      for (int a = 0; a < c; ++a) {  // kept symmetric: both halves rounded alike
        for (int b = 0; b < a; ++b) p(a, b) = p(b, a) = 0.5 * (p(a, b) + p(b, a));
      }
    }
  }
  return chi_square;
}

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

void AddBlock(Triplets& t, int row, int col, const Eigen::MatrixXd& block) {
  for (int r = 0; r < block.rows(); ++r) {
    for (int s = 0; s < block.cols(); ++s) {
      if (block(r, s) != 0) t.emplace_back(row + r, col + s, block(r, s));
    }
  }
}

// The chain's priors: N(0, I) on the first state and the steps between
// knots, into the states' information (x at `first_state`).
void AddChainPriors(const CorrelatedErrors& chain, int first_state, Triplets& t) {
  const int c = chain.size();
  for (int q = 0; q < c; ++q) t.emplace_back(first_state + q, first_state + q, 1.0);
  for (std::size_t k = 1; k < chain.num_knots(); ++k) {
    const int before = first_state + c * static_cast<int>(k - 1), now = before + c;
    for (int q = 0; q < c; ++q) {
      const double a = chain.Decay(k, q), s2 = chain.StepInformation(k, q);
      t.emplace_back(now + q, now + q, s2);
      t.emplace_back(before + q, before + q, a * a * s2);
      t.emplace_back(now + q, before + q, -a * s2);
      t.emplace_back(before + q, now + q, -a * s2);
    }
  }
}

}  // namespace

// The general path: states and targets in one sparse LDLT.
ReducedSystem ReduceWithChainSparse(int k, const std::vector<ChainedRows>& observations,
                                    const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                    const std::vector<double>& offsets, bool with_gradient, bool want_targets) {
  const int c = chain.size();
  const int blocks = static_cast<int>(priors.size());
  const int first_state = 3 * blocks;
  const int nx = first_state + c * static_cast<int>(chain.num_knots());
  Eigen::MatrixXd h_ss = Eigen::MatrixXd::Zero(k, k), h_xs = Eigen::MatrixXd::Zero(nx, k);
  Eigen::VectorXd g_s = Eigen::VectorXd::Zero(k), g_x = Eigen::VectorXd::Zero(nx);
  Triplets t;
  t.reserve(observations.size() * (9 + 6 * c + c * c) + 4 * nx);
  std::vector<char> block_used(blocks, 0);
  for (const ChainedRows& o : observations) {
    const int m = o.rows.rows;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const Eigen::Map<const RowMajor> js(o.rows.sensor_jacobian, m, k);
    const Eigen::Map<const Eigen::VectorXd> r(o.rows.residual, m);
    const Eigen::MatrixXd ju = -Eigen::Map<const RowMajor>(chain.EffectOf(o.observation), 3, c).topRows(m);
    const int u = first_state + c * chain.knot_of[o.observation];
    const double w = o.weight;
    h_ss.noalias() += w * js.transpose() * js;
    h_xs.middleRows(u, c).noalias() += w * ju.transpose() * js;
    AddBlock(t, u, u, w * ju.transpose() * ju);
    if (with_gradient) {
      g_s.noalias() += w * js.transpose() * r;
      g_x.segment(u, c).noalias() += w * ju.transpose() * r;
    }
    if (o.rows.block < 0) continue;
    const int p = 3 * o.rows.block;
    block_used[o.rows.block] = 1;
    const Eigen::Map<const RowMajor> jp(o.rows.target_jacobian, m, 3);
    h_xs.middleRows(p, 3).noalias() += w * jp.transpose() * js;
    AddBlock(t, p, p, w * jp.transpose() * jp);
    const Eigen::MatrixXd pu = w * jp.transpose() * ju;
    AddBlock(t, p, u, pu);
    AddBlock(t, u, p, pu.transpose());
    if (with_gradient) g_x.segment(p, 3).noalias() += w * jp.transpose() * r;
  }
  for (int b = 0; b < blocks; ++b) {
    const double sigma = priors[b].sigma_m;
    // A tie target none of whose observations is given is held: its block
    // is set apart with a unit diagonal, and reported as not placed.
    const double diagonal = sigma > 0 ? 1.0 / (sigma * sigma) : block_used[b] ? 0.0 : 1.0;
    for (int a = 0; a < 3; ++a) {
      if (diagonal != 0) t.emplace_back(3 * b + a, 3 * b + a, diagonal);
      if (with_gradient && sigma > 0) g_x[3 * b + a] += offsets[3 * b + a] / (sigma * sigma);
    }
  }
  AddChainPriors(chain, first_state, t);
  Eigen::SparseMatrix<double> h_xx(nx, nx);
  h_xx.setFromTriplets(t.begin(), t.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h_xx);
  if (ldlt.info() != Eigen::Success) {
    throw std::runtime_error("the chain of POS error states could not be eliminated (its information is singular)");
  }
  const Eigen::MatrixXd y = ldlt.solve(h_xs);  // H_xx^-1 H_xs
  ReducedSystem out;
  out.information = h_ss - h_xs.transpose() * y;
  out.information = 0.5 * (out.information + out.information.transpose());
  out.gradient = with_gradient ? Eigen::VectorXd(g_s - y.transpose() * g_x) : Eigen::VectorXd::Zero(k);
  if (!want_targets) return out;
  out.targets.resize(blocks);
  for (int b = 0; b < blocks; ++b) {
    TargetInformation& target = out.targets[b];
    target.h_ps = Eigen::MatrixXd::Zero(3, k);
    if (priors[b].sigma_m <= 0 && !block_used[b]) continue;  // not placed: h_pp zero
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(nx, 3);
    unit.middleRows(3 * b, 3).setIdentity();
    const Eigen::Matrix3d given_terms = ldlt.solve(unit).middleRows(3 * b, 3);
    target.h_pp = (0.5 * (given_terms + given_terms.transpose())).inverse();
    target.h_ps = target.h_pp * y.middleRows(3 * b, 3);
  }
  return out;
}

ReducedSystem ReduceWithChain(int k, const std::vector<ChainedRows>& observations, const CorrelatedErrors& chain,
                              const std::vector<BlockPrior>& priors, const std::vector<double>& offsets,
                              bool with_gradient, bool want_targets, ChainElimination how, int threads) {
  const bool banded = how == ChainElimination::kBanded ||
                      (how == ChainElimination::kAutomatic &&
                       k + 3 * static_cast<int>(priors.size()) <= kLargestBorderForBandedChain);
  return banded ? internal::ReduceWithChainBanded(k, observations, chain, priors, offsets, with_gradient, want_targets,
                                                  threads)
                : ReduceWithChainSparse(k, observations, chain, priors, offsets, with_gradient, want_targets);
}

}  // namespace eocal::calib
