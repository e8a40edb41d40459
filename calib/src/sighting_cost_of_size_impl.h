// The Ceres cost of a sighting residual for a free-term block of K terms.
// Internal to eocal::calib: each K is instantiated in a translation unit of
// its own (calib/CMakeLists.txt says why).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include "eocal/calib/sighting_residual.h"

namespace eocal::calib::internal {

template <int K>
ceres::CostFunction* MakeSightingCostOfSize(const SightingResidual& residual, bool adjusted_target) {
  if (adjusted_target) {
    return new ceres::AutoDiffCostFunction<SightingResidual, 3, K, 3>(new SightingResidual(residual));
  }
  return new ceres::AutoDiffCostFunction<SightingResidual, 3, K>(new SightingResidual(residual));
}

}  // namespace eocal::calib::internal
