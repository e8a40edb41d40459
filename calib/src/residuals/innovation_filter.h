// The Kalman filter over unit first-order Gauss-Markov states in time that
// decorrelates observations whose errors share a part correlated in time,
// run on several data columns at once (the gain does not depend on the
// data). Row r, in time order, is
//
//   z_r = (columns of data, m x columns) = H_r u(t_r) + n_r + (the data's own part),
//   n_r ~ N(0, R_r) independent, u unit Gauss-Markov states with
//   correlation times tau (the exact discrete step between rows),
//
// and the filter returns the sums of the innovations' whitened outer
// products, sum_r (L_r^-1 nu_r)^T (L_r^-1 nu_r) with L_r L_r^T their
// covariance, and sum_r log det of it: for columns [e | X] these are
// e^T V^-1 e, X^T V^-1 e, X^T V^-1 X and log det V of the whole stacked
// covariance V, linear in the rows. Used by the noise estimate's
// likelihood (estimators/noise_components.h) and by locate's generalised
// least squares over a target's sightings (targets/locate.h).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstddef>

#include "eocal/geo/sighting_noise.h"

namespace eocal::calib::internal {

/// The filter's matrices with their largest sizes fixed (no heap, and
/// Eigen's small-product paths): at most 3 rows per observation, every
/// noisy quantity a state and one more (locate's terrain height error),
/// and up to kMaxFilterColumns data columns.
inline constexpr int kMaxFilterStates = geo::kNumNoisy + 1;
inline constexpr int kMaxFilterColumns = 1 + 64;
template <int MaxRows, int MaxCols>
using Bounded = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxRows, MaxCols>;
using SmallMatrix = Bounded<3, 3>;

/// One row as the filter reads it; the caller's RowAt fills it.
struct FilterRowView {
  int m = 3;
  double time_s = 0;
  bool new_knot = true;                  ///< the first row at its time (the states step before it)
  SmallMatrix covariance;                ///< R_r, m x m
  Bounded<3, kMaxFilterStates> effect;   ///< H_r, m x states
  Bounded<3, kMaxFilterColumns> data;    ///< z_r, m x columns
};

struct InnovationSums {
  Eigen::MatrixXd sums;  ///< columns x columns, the lower triangle
  double log_det = 0;
  bool ok = true;        ///< every innovation covariance positive definite
};

/// Runs the filter over `rows` rows with `states` states (correlation times
/// `tau_s`, s) on `columns` data columns; row_at(r, view) fills row r.
template <class RowAt>
InnovationSums FilterInnovations(std::size_t rows, int states, int columns, const Eigen::VectorXd& tau_s,
                                 const RowAt& row_at) {
  const int c = states;
  InnovationSums out;
  out.sums = Eigen::MatrixXd::Zero(columns, columns);
  Bounded<kMaxFilterStates, kMaxFilterColumns> state_mean = Bounded<kMaxFilterStates, kMaxFilterColumns>::Zero(c, columns);
  Bounded<kMaxFilterStates, kMaxFilterStates> state_covariance =
      Bounded<kMaxFilterStates, kMaxFilterStates>::Identity(c, c);
  Bounded<kMaxFilterStates, 3> ph(c, 3), gain(c, 3);
  Eigen::ArrayXd a(c);
  FilterRowView row;
  double time_s = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    row_at(r, row);
    const int m = row.m;
    if (c > 0 && row.new_knot && r > 0) {
      // The exact discrete step of unit Gauss-Markov states over the gap.
      a = (-(row.time_s - time_s) / tau_s.array()).exp();
      state_mean.array().colwise() *= a;
      for (int i = 0; i < c; ++i) {
        for (int j = 0; j <= i; ++j) {
          // Kept symmetric by hand: the updates below round each half alike
          // only in exact arithmetic.
          const double v = 0.5 * (state_covariance(i, j) + state_covariance(j, i)) * a[i] * a[j];
          state_covariance(i, j) = state_covariance(j, i) = v;
        }
        state_covariance(i, i) += 1 - a[i] * a[i];
      }
    }
    time_s = row.time_s;
    SmallMatrix covariance = row.covariance;
    auto innovation = row.data.topRows(m);
    if (c > 0) {
      const auto hm = row.effect.topRows(m);
      auto phm = ph.leftCols(m);
      // Products of a few rows and columns: coefficient-wise (lazyProduct),
      // where Eigen's blocked product would spend its time in set-up.
      innovation.noalias() -= hm.lazyProduct(state_mean);
      phm.noalias() = state_covariance.lazyProduct(hm.transpose());
      covariance.noalias() += hm.lazyProduct(phm);
    }
    const Eigen::LLT<SmallMatrix> llt(covariance);
    if (llt.info() != Eigen::Success) {
      out.ok = false;
      return out;
    }
    if (c > 0) {
      const SmallMatrix inverse = llt.solve(SmallMatrix::Identity(m, m));
      auto gm = gain.leftCols(m);
      gm.noalias() = ph.leftCols(m) * inverse;  // P H^T S^-1
      state_mean.noalias() += gm.lazyProduct(innovation);
      state_covariance.noalias() -= gm.lazyProduct(ph.leftCols(m).transpose());
    }
    llt.matrixL().solveInPlace(innovation);
    out.sums.selfadjointView<Eigen::Lower>().rankUpdate(innovation.transpose());
    out.log_det += 2 * llt.matrixLLT().diagonal().array().log().sum();
  }
  return out;
}

}  // namespace eocal::calib::internal
