// The one pseudo-inverse of an information matrix over terms of different
// units: what the covariance, the observability analysis, the model check
// and the prior shares invert.
#pragma once

#include <Eigen/Core>

namespace eocal::calib {

/// The information H (internal units) scaled by each term's characteristic
/// size, D H D with D = diag(typical) (geo::TermInfo::typical: terms of
/// different units then compare, and the null-space test judges them
/// alike), its eigen-decomposition, and its pseudo-inverse brought back to
/// internal units: D (sum over kept directions v v^T / lambda) D, the
/// directions kept being those whose eigenvalue exceeds `tolerance` of the
/// largest (and zero).
struct ScaledInverse {
  Eigen::MatrixXd inverse;       ///< internal units^2; not symmetrised
  Eigen::VectorXd eigenvalues;   ///< of D H D, ascending
  Eigen::MatrixXd eigenvectors;  ///< of D H D, columns
  bool deficient = false;        ///< some direction was dropped
  /// Whether direction k (an eigenvalue) is kept.
  bool Kept(Eigen::Index k) const { return kept_floor_ < eigenvalues[k] && eigenvalues[k] > 0; }
  double kept_floor_ = 0;        ///< tolerance x the largest eigenvalue
};

ScaledInverse InvertScaled(const Eigen::MatrixXd& information, const Eigen::VectorXd& typical, double tolerance);

}  // namespace eocal::calib
