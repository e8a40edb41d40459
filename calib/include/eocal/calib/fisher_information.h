// The Fisher information of a flight: what the Cramer-Rao bound and the
// flight planner are made of.
#pragma once

#include <vector>

#include "eocal/calib/linear_estimator.h"
#include "eocal/calib/problem.h"

namespace eocal::calib {

/// sum_i J_i^T S_i^-1 J_i (1/rad^2) over the observations: J_i the 3x5
/// Jacobian of observation i's target (east, north, up at its control
/// point, metres) with respect to the five errors at `errors_rad`, S_i its
/// covariance (SightingCovariances). For normal noise its inverse is the
/// Cramer-Rao bound of any unbiased estimator of the five errors.
Matrix5d FisherInformation(const CalibrationProblem& problem,
                           const std::vector<Eigen::Matrix3d>& covariances,
                           const geo::InstallationErrors& errors_rad);

}  // namespace eocal::calib
