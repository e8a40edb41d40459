// The Fisher information of a flight: what the Cramer-Rao bound and the
// flight planner are made of.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eocal/calib/problem.h"
#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/sensor_config.h"

namespace eocal::calib {

/// sum_i J_i^T S_i^-1 J_i (1 / internal unit^2) over the observations, over
/// the free terms of `config` at its values: J_i the Jacobian of observation
/// i's target (east, north, up at its control point, metres), S_i its
/// covariance (ObservationCovariances). The same residuals as the solve (the
/// Bundle). For normal noise its inverse is the Cramer-Rao bound of any
/// unbiased estimator of the free terms.
Eigen::MatrixXd FisherInformation(const CalibrationProblem& problem,
                                  const std::vector<Eigen::Matrix3d>& covariances,
                                  const SensorConfig& config);

/// The same for the noise `noise` propagated at `at` (NoisePropagatedAt):
/// with a part correlated in time, J^T Sigma^-1 J over the whole flight
/// (Sigma the observations' joint covariance; blocks/pos_error_chain.h),
/// the bound a solve that knows the correlation can reach. Without one,
/// the same as above with ObservationCovariances.
Eigen::MatrixXd FisherInformation(const CalibrationProblem& problem, const SightingNoise& noise,
                                  const geo::SensorVector& at, const SensorConfig& config);

}  // namespace eocal::calib
