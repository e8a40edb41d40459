#include "eocal/calib/sighting_residual.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace eocal::calib {
namespace internal {

// Defined in sighting_cost_of_size_impl.h, instantiated once per K in the
// generated sighting_cost_of_size_K.cc.
template <int K>
ceres::CostFunction* MakeSightingCostOfSize(const SightingResidual& residual, bool adjusted_target);

}  // namespace internal

static_assert(EOCAL_SENSOR_BLOCK_SIZES == geo::kNumTerms,
              "calib/CMakeLists.txt's EOCAL_SENSOR_BLOCK_SIZES must list 1 to geo::kNumTerms");

namespace {

// The Jets carry one derivative per free term (and per target coordinate):
// a block size per number of free terms keeps the five-angle solve at
// Jet<5>, whatever the catalogue holds, instead of paying for every term.
template <int... Sizes>
ceres::CostFunction* MakeOfSize(int k, const SightingResidual& residual, bool adjusted_target,
                                std::integer_sequence<int, Sizes...>) {
  ceres::CostFunction* cost = nullptr;
  ((k == Sizes + 1 ? (cost = internal::MakeSightingCostOfSize<Sizes + 1>(residual, adjusted_target), true)
                   : false) ||
   ...);
  return cost;
}

}  // namespace

ceres::CostFunction* MakeSightingCost(const SightingResidual& residual, bool adjusted_target) {
  const int k = residual.sensor().layout.size();
  if (k < 1 || k > geo::kNumTerms) {
    throw std::logic_error("MakeSightingCost: a solve needs 1 to " + std::to_string(geo::kNumTerms) +
                           " free terms, not " + std::to_string(k));
  }
  return MakeOfSize(k, residual, adjusted_target, std::make_integer_sequence<int, geo::kNumTerms>{});
}

}  // namespace eocal::calib
