#include "eocal/calib/blocks/sensor_block.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace eocal::calib {

SensorPrior MakeSensorPrior(const SensorConfig& config, double default_prior_sizes) {
  const ParameterLayout& layout = config.free;
  const int k = layout.size();
  const TermPrior user = config.prior.On(layout);
  SensorPrior prior;
  prior.information = Eigen::MatrixXd::Zero(k, k);
  prior.mean = Eigen::VectorXd::Zero(k);
  std::vector<bool> covered(k, false);
  if (!user.empty()) {
    const int m = static_cast<int>(user.terms.size());
    std::vector<int> at(m);
    for (int a = 0; a < m; ++a) at[a] = layout.IndexOf(user.terms[a]);
    const Eigen::MatrixXd information = user.covariance.inverse();
    for (int a = 0; a < m; ++a) {
      covered[at[a]] = true;
      prior.mean[at[a]] = user.mean[a];
      for (int b = 0; b < m; ++b) prior.information(at[a], at[b]) = information(a, b);
    }
  }
  if (default_prior_sizes > 0) {
    const Eigen::VectorXd sigma = default_prior_sizes * layout.TypicalSizes();
    for (int i = 0; i < k; ++i) {
      if (!covered[i]) prior.information(i, i) = 1.0 / (sigma[i] * sigma[i]);
    }
  }
  if (k > 0 && !prior.information.isZero(0)) {
    // A = U with U^T U = the information (upper Cholesky factor); rows of
    // the terms without any prior are zero.
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(prior.information);
    prior.sqrt_information =
        (ldlt.transpositionsP().transpose() * Eigen::MatrixXd(ldlt.matrixL()) *
         ldlt.vectorD().cwiseMax(0.0).cwiseSqrt().asDiagonal())
            .transpose();
  }
  return prior;
}

}  // namespace eocal::calib
