#include "eocal/calib/residuals/sighting_residual.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace eocal::calib {
namespace internal {

// Defined in sighting_cost_of_size_impl.h, instantiated once per K in the
// generated sighting_cost_of_size_K.cc.
template <int K>
ceres::CostFunction* MakeSightingCostOfSize(const SightingResidual& residual, bool adjusted_target);
template <int K>
std::unique_ptr<SightingCosts> MakeSightingCostsOfSize(bool adjusted_target, std::size_t capacity);

}  // namespace internal

static_assert(EOCAL_SENSOR_BLOCK_SIZES == geo::kNumTerms,
              "calib/CMakeLists.txt's EOCAL_SENSOR_BLOCK_SIZES must list 1 to geo::kNumTerms");

SightingCost::SightingCost(int free_terms, bool adjusted_target, const std::vector<char>* excluded,
                           std::size_t index)
    : excluded_(excluded), index_(index) {
  set_num_residuals(3);
  mutable_parameter_block_sizes()->push_back(free_terms);
  if (adjusted_target) mutable_parameter_block_sizes()->push_back(3);
}

bool SightingCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (excluded_ == nullptr || !(*excluded_)[index_]) return EvaluateAlways(parameters, residuals, jacobians);
  // Set aside: no cost, no slope.
  std::fill(residuals, residuals + 3, 0.0);
  for (std::size_t b = 0; jacobians != nullptr && b < parameter_block_sizes().size(); ++b) {
    if (jacobians[b] != nullptr) std::fill(jacobians[b], jacobians[b] + 3 * parameter_block_sizes()[b], 0.0);
  }
  return true;
}

namespace {

void CheckSize(int k) {
  if (k < 1 || k > geo::kNumTerms) {
    throw std::logic_error("a solve needs 1 to " + std::to_string(geo::kNumTerms) + " free terms, not " +
                           std::to_string(k));
  }
}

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

template <int... Sizes>
std::unique_ptr<SightingCosts> MakeStoreOfSize(int k, bool adjusted_target, std::size_t capacity,
                                               std::integer_sequence<int, Sizes...>) {
  std::unique_ptr<SightingCosts> store;
  ((k == Sizes + 1 ? (store = internal::MakeSightingCostsOfSize<Sizes + 1>(adjusted_target, capacity), true)
                   : false) ||
   ...);
  return store;
}

}  // namespace

namespace {

// A cost that owns the data its residual points at.
class SelfContainedSightingCost final : public ceres::CostFunction {
 public:
  SelfContainedSightingCost(const geo::SightingGeometry<double>& geometry, const TargetFrame& target,
                            const Eigen::Matrix3d& sqrt_information, const SensorBlock& sensor,
                            bool adjusted_target)
      : geometry_(geometry), target_(target), sqrt_information_(sqrt_information), sensor_(sensor) {
    const int k = sensor_.layout.size();
    CheckSize(k);
    cost_.reset(MakeOfSize(k, SightingResidual(&geometry_, &target_, &sqrt_information_, &sensor_),
                           adjusted_target, std::make_integer_sequence<int, geo::kNumTerms>{}));
    set_num_residuals(3);
    *mutable_parameter_block_sizes() = cost_->parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return cost_->Evaluate(parameters, residuals, jacobians);
  }

 private:
  geo::SightingGeometry<double> geometry_;
  TargetFrame target_;
  Eigen::Matrix3d sqrt_information_;
  SensorBlock sensor_;
  std::unique_ptr<ceres::CostFunction> cost_;
};

}  // namespace

ceres::CostFunction* MakeSightingCost(const geo::SightingGeometry<double>& geometry, const TargetFrame& target,
                                      const Eigen::Matrix3d& sqrt_information, const SensorBlock& sensor,
                                      bool adjusted_target) {
  return new SelfContainedSightingCost(geometry, target, sqrt_information, sensor, adjusted_target);
}

std::unique_ptr<SightingCosts> MakeSightingCosts(int free_terms, bool adjusted_target, std::size_t capacity) {
  CheckSize(free_terms);
  return MakeStoreOfSize(free_terms, adjusted_target, capacity, std::make_integer_sequence<int, geo::kNumTerms>{});
}

}  // namespace eocal::calib
