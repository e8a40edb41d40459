#include "eocal/calib/simulate/fisher_information.h"

#include <stdexcept>

#include "eocal/calib/blocks/bundle.h"

namespace eocal::calib {

Eigen::MatrixXd FisherInformation(const CalibrationProblem& problem,
                                  const std::vector<Eigen::Matrix3d>& covariances,
                                  const SensorConfig& config) {
  BundleOptions options;
  options.loss = Loss::kNone;
  options.default_prior_sizes = 0;
  const Bundle bundle(problem, covariances, config, options);
  if (!bundle.failure().empty()) throw std::runtime_error(bundle.failure());
  return bundle.Information(std::vector<bool>(problem.observations.size(), true),
                            /*with_loss=*/false, /*with_prior=*/false);
}

Eigen::MatrixXd FisherInformation(const CalibrationProblem& problem, const SightingNoise& noise,
                                  const geo::SensorVector& at, const SensorConfig& config) {
  BundleOptions options;
  options.loss = Loss::kNone;
  options.default_prior_sizes = 0;
  const Bundle bundle(PrepareObservations(problem, noise, at), config, options);
  if (!bundle.failure().empty()) throw std::runtime_error(bundle.failure());
  return bundle.Information(std::vector<bool>(problem.observations.size(), true),
                            /*with_loss=*/false, /*with_prior=*/false);
}

}  // namespace eocal::calib
