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
#include <stdexcept>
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

}  // namespace

ChainBorder EliminateChainToBorder(int k, const std::vector<ChainedRows>& observations,
                                   const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                   const std::vector<double>& offsets, bool with_gradient) {
  const int c = chain.size(), m = k + 3 * static_cast<int>(priors.size());
  const std::size_t knots = chain.num_knots();
  std::vector<int> entry(chain.knot_of.size(), -1);
  for (std::size_t e = 0; e < observations.size(); ++e) entry[observations[e].observation] = static_cast<int>(e);
  std::vector<char> used(priors.size(), 0);
  Border b{Eigen::MatrixXd::Zero(m, m), Eigen::VectorXd::Zero(m)};
  StateMatrix l_before;  // L_{k-1}
  StateByBorder z_before;  // Z_{k-1}
  for (std::size_t knot = 0; knot < knots; ++knot) {
    // Knot k's block of the states' information, with both of its priors:
    // (u_k - a u_{k-1}) / s and (u_{k+1} - a' u_k) / s'.
    StateMatrix a = StateMatrix::Zero(c, c);
    StateByBorder r = StateByBorder::Zero(c, m + 1);
    StateVector coupling = StateVector::Zero(c);  // C_k's diagonal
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
      const int e = entry[chain.by_knot[s]];
      if (e < 0) continue;
      const ChainedRows& o = observations[e];
      const int rows = o.rows.rows;
      const RowsByStates ju = -Eigen::Map<const RowMajor>(chain.EffectOf(o.observation), 3, c).topRows(rows);
      const RowsByBorder jb = BorderJacobian(o, k, m);
      const Eigen::Map<const Eigen::VectorXd> res(o.rows.residual, rows);
      const double w = o.weight;
      a.noalias() += w * ju.transpose() * ju;
      r.leftCols(m).noalias() += w * ju.transpose() * jb;
      b.h.noalias() += w * jb.transpose() * jb;
      if (with_gradient) {
        r.col(m).noalias() += w * ju.transpose() * res;
        b.g.noalias() += w * jb.transpose() * res;
      }
      if (o.rows.block >= 0) used[o.rows.block] = 1;
    }
    if (knot > 0) {
      // E_k = C_k L_{k-1}^-T: C_k is diagonal.
      const StateMatrix e =
          coupling.asDiagonal() * l_before.triangularView<Eigen::Lower>().solve(StateMatrix::Identity(c, c)).transpose();
      a.noalias() -= e * e.transpose();
      r.noalias() -= e * z_before;
    }
    const Eigen::LLT<StateMatrix> llt(a);
    if (llt.info() != Eigen::Success) {
      throw std::runtime_error("the chain of POS error states could not be eliminated (its information is singular)");
    }
    l_before = llt.matrixL();
    z_before = l_before.triangularView<Eigen::Lower>().solve(r);
    const auto zb = z_before.leftCols(m);
    b.h.noalias() -= zb.transpose() * zb;
    if (with_gradient) b.g.noalias() -= zb.transpose() * z_before.col(m);
  }
  AddTargetPriors(k, priors, offsets, used, with_gradient, b);
  return {std::move(b.h), std::move(b.g), std::move(used)};
}

ReducedSystem ReduceWithChainBanded(int k, const std::vector<ChainedRows>& observations,
                                    const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                    const std::vector<double>& offsets, bool with_gradient, bool want_targets) {
  ChainBorder border = EliminateChainToBorder(k, observations, chain, priors, offsets, with_gradient);
  return ReduceTheBorder(k, Border{std::move(border.h), std::move(border.g)}, priors, border.used, with_gradient,
                         want_targets);
}

}  // namespace eocal::calib::internal
