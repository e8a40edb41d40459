// The chain of POS error states eliminated in time order: the states'
// information is block tridiagonal (each observation touches one knot, each
// prior two neighbours), the terms and the adjusted targets a dense border.
// Its Cholesky factor is block bidiagonal,
//
//   L_k L_k^T = A_k - E_k E_k^T,   E_k = C_k L_{k-1}^-T
//
// (A_k knot k's block, C_k its coupling to knot k-1: the Gauss-Markov
// step's), and with Z_k = L_k^-1 (R_k - E_k Z_{k-1}) for the border's rows
// R_k = [H_kb | g_k] the reduced system is S = H_bb - sum_k Z_k^T Z_k: one
// pass over the knots in time order, each knot's blocks built, used and
// dropped, in time and memory linear in the flight.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <future>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "chain_elimination.h"

namespace eocal::calib::internal {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// Fixed upper bounds on the sizes (no allocation per knot or observation):
// c <= the noisy quantities, the border <= kLargestBorderForBandedChain.
constexpr int kMaxStates = geo::kNumNoisy, kMaxBorder = kLargestBorderForBandedChain;
using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxStates>;
using StateByBorder = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxBorder + 1>;
using RowsByBorder = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxBorder>;
using RowsByStates = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxStates>;
using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;

// The border's part of the sums: the information over terms and targets,
// and its gradient.
struct Border {
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
};

// One observation's rows over the border: its terms' Jacobian, and its
// target's in that target's three columns.
RowsByBorder BorderJacobian(const ChainedRows& o, int k, int m) {
  const int rows = o.rows.rows;
  RowsByBorder j = RowsByBorder::Zero(rows, m);
  j.leftCols(k) = Eigen::Map<const RowMajor>(o.rows.sensor_jacobian, rows, k);
  if (o.rows.block >= 0) {
    j.middleCols(k + 3 * o.rows.block, 3) = Eigen::Map<const RowMajor>(o.rows.target_jacobian, rows, 3);
  }
  return j;
}

// The targets' priors (and a held block for a tie target none of whose
// observations is given) into the border.
void AddTargetPriors(int k, const std::vector<BlockPrior>& priors, const std::vector<double>& offsets,
                     const std::vector<char>& used, bool with_gradient, Border& b) {
  for (std::size_t t = 0; t < priors.size(); ++t) {
    const int p = k + 3 * static_cast<int>(t);
    const double sigma = priors[t].sigma_m;
    const double diagonal = sigma > 0 ? 1.0 / (sigma * sigma) : used[t] ? 0.0 : 1.0;
    for (int a = 0; a < 3; ++a) {
      b.h(p + a, p + a) += diagonal;
      if (with_gradient && sigma > 0) b.g[p + a] += offsets[3 * t + a] / (sigma * sigma);
    }
  }
}

// S and g over the terms with the targets eliminated, and what each target keeps.
ReducedSystem ReduceTheBorder(int k, const Border& b, const std::vector<BlockPrior>& priors,
                              const std::vector<char>& used, bool with_gradient, bool want_targets) {
  const int targets = static_cast<int>(priors.size()), t3 = 3 * targets;
  ReducedSystem out;
  if (targets == 0) {
    out.information = 0.5 * (b.h + b.h.transpose());
    out.gradient = with_gradient ? b.g : Eigen::VectorXd::Zero(k);
    return out;
  }
  const Eigen::MatrixXd s_pp = b.h.bottomRightCorner(t3, t3), s_ps = b.h.bottomLeftCorner(t3, k);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(s_pp);
  const Eigen::MatrixXd y = ldlt.solve(s_ps);  // S_pp^-1 S_ps
  out.information = b.h.topLeftCorner(k, k) - s_ps.transpose() * y;
  out.information = 0.5 * (out.information + out.information.transpose());
  out.gradient = with_gradient ? Eigen::VectorXd(b.g.head(k) - y.transpose() * b.g.tail(t3)) : Eigen::VectorXd::Zero(k);
  if (!want_targets) return out;
  const Eigen::MatrixXd given_terms = ldlt.solve(Eigen::MatrixXd::Identity(t3, t3));
  out.targets.resize(targets);
  for (int t = 0; t < targets; ++t) {
    TargetInformation& target = out.targets[t];
    target.h_ps = Eigen::MatrixXd::Zero(3, k);
    if (priors[t].sigma_m <= 0 && !used[t]) continue;  // not placed: h_pp zero
    const Eigen::Matrix3d c = given_terms.block(3 * t, 3 * t, 3, 3);
    target.h_pp = (0.5 * (c + c.transpose())).inverse();
    target.h_ps = target.h_pp * y.middleRows(3 * t, 3);
  }
  return out;
}

// L^-1 of a small lower-triangular L by forward substitution: what both of a
// knot's solves need (E_k and Z_k), once, where Eigen's triangular solve of
// a matrix spends its time in set-up at these sizes.
StateMatrix InverseOfLower(const StateMatrix& l) {
  const int c = static_cast<int>(l.rows());
  StateMatrix inverse = StateMatrix::Zero(c, c);
  for (int j = 0; j < c; ++j) {
    inverse(j, j) = 1 / l(j, j);
    for (int i = j + 1; i < c; ++i) {
      double sum = 0;
      for (int k = j; k < i; ++k) sum += l(i, k) * inverse(k, j);
      inverse(i, j) = -sum / l(i, i);
    }
  }
  return inverse;
}

// Rows [J | r] gathered for a rank update of the border's lower triangle
// and its gradient, sign times J^T [J | r], a batch at a time.
class BorderRows {
 public:
  explicit BorderRows(int m) : m_(m), rows_(kBatchRows, m + 1) {}
  template <class Jacobian, class Residual>
  void Add(const Jacobian& j, const Residual& r, Border& b, double sign = 1) {
    const int n = static_cast<int>(j.rows());
    if (used_ + n > kBatchRows) Flush(b, sign);
    rows_.block(used_, 0, n, m_) = j;
    rows_.block(used_, m_, n, 1) = r;
    used_ += n;
  }
  void Flush(Border& b, double sign = 1) {
    if (used_ == 0) return;
    const auto rows = rows_.topRows(used_);
    b.h.selfadjointView<Eigen::Lower>().rankUpdate(rows.leftCols(m_).transpose(), sign);
    b.g.noalias() += sign * rows.leftCols(m_).transpose() * rows.col(m_);
    used_ = 0;
  }

 private:
  static constexpr int kBatchRows = 384;  // 64 knots of six states; 128 observations
  int m_;
  Eigen::MatrixXd rows_;
  int used_ = 0;
};

}  // namespace

namespace {

// The knots' blocks of the states' information before the elimination,
// a chunk of knots at a time, each knot's stored in exactly its size: A_k
// (both of its priors, (u_k - a u_{k-1}) / s and (u_{k+1} - a' u_k) / s',
// and its observations), R_k = [its coupling to the border | its gradient]
// and C_k's diagonal (the step's coupling to knot k-1).
class KnotBlocks {
 public:
  void Reset(std::size_t knots, int c, int m) {
    c_ = c;
    m_ = m;
    stride_ = static_cast<std::size_t>(c) * (c + m + 1 + 1);
    storage_.assign(knots * stride_, 0.0);
    size_ = knots;
  }
  std::size_t size() const { return size_; }
  Eigen::Map<Eigen::MatrixXd> a(std::size_t j) { return {storage_.data() + j * stride_, c_, c_}; }
  Eigen::Map<Eigen::MatrixXd> r(std::size_t j) { return {storage_.data() + j * stride_ + c_ * c_, c_, m_ + 1}; }
  Eigen::Map<Eigen::VectorXd> coupling(std::size_t j) {
    return {storage_.data() + j * stride_ + static_cast<std::size_t>(c_) * (c_ + m_ + 1), c_};
  }

 private:
  int c_ = 0, m_ = 0;
  std::size_t stride_ = 0, size_ = 0;
  std::vector<double> storage_;
};

// What the elimination reads of the observations, and the border's sums of
// them (the gathering's own, apart from the elimination's).
struct Gathering {
  int k = 0, m = 0;
  const std::vector<ChainedRows>* observations = nullptr;
  const CorrelatedErrors* chain = nullptr;
  std::vector<int> entry;  // per observation: its index in `observations`, or -1
  bool with_gradient = true;
  std::vector<char> used;
  Border sums;
  BorderRows rows;
  explicit Gathering(int m) : rows(m) {}
};

// Knots [begin, end)'s blocks into `out`, their observations into the border.
void GatherKnots(std::size_t begin, std::size_t end, Gathering& g, KnotBlocks& out) {
  const CorrelatedErrors& chain = *g.chain;
  const int c = chain.size(), k = g.k, m = g.m;
  const std::size_t knots = chain.num_knots();
  out.Reset(end - begin, c, m);  // zero
  for (std::size_t knot = begin; knot < end; ++knot) {
    auto a = out.a(knot - begin);
    auto r = out.r(knot - begin);
    auto coupling = out.coupling(knot - begin);
    for (int q = 0; q < c; ++q) {
      if (knot == 0) {
        a(q, q) += 1;
      } else {
        const double d = chain.Decay(knot, q), s2 = chain.StepInformation(knot, q);
        a(q, q) += s2;
        coupling[q] = -d * s2;
      }
      if (knot + 1 < knots) {
        const double d = chain.Decay(knot + 1, q);
        a(q, q) += d * d * chain.StepInformation(knot + 1, q);
      }
    }
    for (std::size_t s = chain.knot_start[knot]; s < chain.knot_start[knot + 1]; ++s) {
      const int e = g.entry[chain.by_knot[s]];
      if (e < 0) continue;
      const ChainedRows& o = (*g.observations)[e];
      const int rows = o.rows.rows;
      const RowsByStates ju = -Eigen::Map<const RowMajor>(chain.EffectOf(o.observation), 3, c).topRows(rows);
      const RowsByBorder jb = BorderJacobian(o, k, m);
      const Eigen::Map<const Eigen::VectorXd> res(o.rows.residual, rows);
      const double w = o.weight;
      // Products of a few rows and columns: coefficient-wise (lazyProduct),
      // where Eigen's blocked product would spend its time in set-up.
      a.noalias() += w * ju.transpose().lazyProduct(ju);
      r.leftCols(m).noalias() += w * ju.transpose().lazyProduct(jb);
      if (g.with_gradient) r.col(m).noalias() += w * ju.transpose() * res;
      if (w > 0) g.rows.Add(std::sqrt(w) * jb, std::sqrt(w) * res, g.sums);
      if (o.rows.block >= 0) g.used[o.rows.block] = 1;
    }
  }
}

// The elimination's state from knot to knot: L_{k-1}^-1 and Z_{k-1}, and
// its part of the border's sums, - sum Z_k^T Z_k.
struct Elimination {
  StateMatrix l_inverse_before;
  StateByBorder z_before;
  Border sums;
  BorderRows rows;
  explicit Elimination(int m) : rows(m) {}
};

void EliminateKnots(std::size_t first, KnotBlocks& blocks, int m, Elimination& el) {
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    StateMatrix a = blocks.a(j);
    StateByBorder r = blocks.r(j);
    if (first + j > 0) {
      // E_k = C_k L_{k-1}^-T: C_k is diagonal.
      const StateMatrix e = blocks.coupling(j).asDiagonal() * el.l_inverse_before.transpose();
      a.noalias() -= e.lazyProduct(e.transpose());
      r.noalias() -= e.lazyProduct(el.z_before);
    }
    const Eigen::LLT<StateMatrix> llt(a);
    if (llt.info() != Eigen::Success) {
      throw std::runtime_error("the chain of POS error states could not be eliminated (its information is singular)");
    }
    el.l_inverse_before = InverseOfLower(llt.matrixL());
    el.z_before.noalias() = el.l_inverse_before.lazyProduct(r);
    el.rows.Add(el.z_before.leftCols(m), el.z_before.col(m), el.sums, -1);
  }
}

}  // namespace

ChainBorder EliminateChainToBorder(int k, const std::vector<ChainedRows>& observations,
                                   const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                   const std::vector<double>& offsets, bool with_gradient, int threads) {
  const int m = k + 3 * static_cast<int>(priors.size());
  const std::size_t knots = chain.num_knots();
  // The border's sums, + sum w J_b^T [J_b | r] over the observations (the
  // gathering's) and - sum Z_k^T Z_k over the knots (the elimination's),
  // gathered as rows and added a batch at a time: one rank update of many
  // rows runs at matrix-product speed where one of 3 or c rows is all
  // overhead (the border is tens of columns).
  Gathering g(m);
  g.k = k;
  g.m = m;
  g.observations = &observations;
  g.chain = &chain;
  g.with_gradient = with_gradient;
  g.entry.assign(chain.knot_of.size(), -1);
  for (std::size_t e = 0; e < observations.size(); ++e) g.entry[observations[e].observation] = static_cast<int>(e);
  g.used.assign(priors.size(), 0);
  g.sums = Border{Eigen::MatrixXd::Zero(m, m), Eigen::VectorXd::Zero(m)};
  Elimination el(m);
  el.sums = Border{Eigen::MatrixXd::Zero(m, m), Eigen::VectorXd::Zero(m)};
  // A chunk of knots at a time: with two threads the next chunk's blocks
  // are gathered while this one's are eliminated (the elimination is a
  // recursion in time; the gathering is not). The same arithmetic in the
  // same order either way: the result does not depend on the threads.
  // Chunks of 1024 knots (a few hundred kB of blocks); a flight of fewer
  // than four chunks is not worth the second thread, and goes a knot at a
  // time (one knot's blocks, reused: nothing allocated per pass).
  constexpr std::size_t kPipelinedChunk = 1024;
  const bool pipelined = threads > 1 && knots > 4 * kPipelinedChunk;
  const std::size_t kChunk = pipelined ? kPipelinedChunk : 1;
  KnotBlocks current, next;
  GatherKnots(0, std::min(kChunk, knots), g, current);
  for (std::size_t begin = 0; begin < knots; begin += kChunk) {
    const std::size_t next_begin = begin + kChunk, next_end = std::min(next_begin + kChunk, knots);
    std::future<void> gathering;
    if (next_begin < knots && pipelined) {
      gathering = std::async(std::launch::async, [&] { GatherKnots(next_begin, next_end, g, next); });
    }
    EliminateKnots(begin, current, m, el);
    if (gathering.valid()) {
      gathering.get();
    } else if (next_begin < knots) {
      GatherKnots(next_begin, next_end, g, next);
    }
    std::swap(current, next);
  }
  g.rows.Flush(g.sums);
  el.rows.Flush(el.sums, -1);
  Border b{g.sums.h + el.sums.h, g.sums.g + el.sums.g};
  b.h.triangularView<Eigen::StrictlyUpper>() = b.h.transpose();
  if (!with_gradient) b.g.setZero();
  AddTargetPriors(k, priors, offsets, g.used, with_gradient, b);
  return {std::move(b.h), std::move(b.g), std::move(g.used)};
}

ReducedSystem ReduceWithChainBanded(int k, const std::vector<ChainedRows>& observations,
                                    const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                    const std::vector<double>& offsets, bool with_gradient, bool want_targets,
                                    int threads) {
  ChainBorder border = EliminateChainToBorder(k, observations, chain, priors, offsets, with_gradient, threads);
  return ReduceTheBorder(k, Border{std::move(border.h), std::move(border.g)}, priors, border.used, with_gradient,
                         want_targets);
}

}  // namespace eocal::calib::internal
