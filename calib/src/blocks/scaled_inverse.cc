#include "eocal/calib/blocks/scaled_inverse.h"

#include <Eigen/Eigenvalues>

namespace eocal::calib {

ScaledInverse InvertScaled(const Eigen::MatrixXd& information, const Eigen::VectorXd& typical, double tolerance) {
  ScaledInverse out;
  const Eigen::MatrixXd scaled = typical.asDiagonal() * information * typical.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  out.eigenvalues = eigen.eigenvalues();
  out.eigenvectors = eigen.eigenvectors();
  const Eigen::Index n = out.eigenvalues.size();
  const double largest = n ? out.eigenvalues.maxCoeff() : 0.0;
  out.kept_floor_ = tolerance * largest;
  Eigen::MatrixXd scaled_inverse = Eigen::MatrixXd::Zero(scaled.rows(), scaled.cols());
  for (Eigen::Index k = 0; k < n; ++k) {
    if (out.Kept(k)) {
      scaled_inverse += out.eigenvectors.col(k) * out.eigenvectors.col(k).transpose() / out.eigenvalues[k];
    } else {
      out.deficient = true;
    }
  }
  out.inverse = typical.asDiagonal() * scaled_inverse * typical.asDiagonal();
  return out;
}

}  // namespace eocal::calib
