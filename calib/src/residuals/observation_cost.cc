#include "eocal/calib/residuals/observation_cost.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "eocal/calib/residuals/observation_kinds.h"

namespace eocal::calib {
namespace internal {

// Defined in observation_cost_of_size_impl.h, instantiated once per K in
// the generated observation_cost_of_size_K.cc (calib/CMakeLists.txt).
template <int K>
std::unique_ptr<ObservationCosts> MakeObservationCostsOfSize(ObservationKind kind, bool adjusted, std::size_t capacity,
                                                             const PreparedObservations* observations,
                                                             const SensorBlock* sensor);
// dynamic_observation_cost.cc.
std::unique_ptr<ObservationCosts> MakeDynamicObservationCosts(ObservationKind kind, bool adjusted, std::size_t capacity,
                                                              const PreparedObservations* observations,
                                                              const SensorBlock* sensor);

}  // namespace internal

ObservationCost::ObservationCost(int rows, int free_terms, bool adjusted_target, const std::vector<char>* excluded,
                                 std::size_t index)
    : excluded_(excluded), index_(index) {
  set_num_residuals(rows);
  mutable_parameter_block_sizes()->push_back(free_terms);
  if (adjusted_target) mutable_parameter_block_sizes()->push_back(3);
}

bool ObservationCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (excluded_ == nullptr || !(*excluded_)[index_]) return EvaluateAlways(parameters, residuals, jacobians);
  // Set aside: no cost, no slope.
  std::fill(residuals, residuals + num_residuals(), 0.0);
  for (std::size_t b = 0; jacobians != nullptr && b < parameter_block_sizes().size(); ++b) {
    if (jacobians[b] != nullptr) {
      std::fill(jacobians[b], jacobians[b] + num_residuals() * parameter_block_sizes()[b], 0.0);
    }
  }
  return true;
}

int LargestFixedBlockSize() { return EOCAL_LARGEST_FIXED_BLOCK; }

namespace {

// The Jets carry one derivative per free term (and per target coordinate):
// a block size per number of free terms keeps the five-angle solve at
// Jet<5>, whatever the catalogue holds, instead of paying for every term.
template <int... Sizes>
std::unique_ptr<ObservationCosts> MakeFixed(int k, ObservationKind kind, bool adjusted, std::size_t capacity,
                                            const PreparedObservations* observations, const SensorBlock* sensor,
                                            std::integer_sequence<int, Sizes...>) {
  std::unique_ptr<ObservationCosts> store;
  ((k == Sizes + 1 ? (store = internal::MakeObservationCostsOfSize<Sizes + 1>(kind, adjusted, capacity, observations,
                                                                               sensor),
                      true)
                   : false) ||
   ...);
  return store;
}

std::unique_ptr<ObservationCosts> MakeCosts(ObservationKind kind, bool adjusted, std::size_t capacity,
                                            const PreparedObservations* observations, const SensorBlock* sensor,
                                            bool dynamic) {
  const int k = sensor->layout.size();
  if (k < 1) throw std::logic_error("a solve needs at least one free term");
  if (dynamic || k > EOCAL_LARGEST_FIXED_BLOCK) return internal::MakeDynamicObservationCosts(kind, adjusted, capacity, observations, sensor);
  return MakeFixed(k, kind, adjusted, capacity, observations, sensor,
                   std::make_integer_sequence<int, EOCAL_LARGEST_FIXED_BLOCK>{});
}

// A cost that owns the observation, the frame and the sensor block it
// points at.
class SelfContainedCost final : public ceres::CostFunction {
 public:
  SelfContainedCost(const PreparedObservations& observations, std::size_t i, const SensorBlock& sensor,
                    bool adjusted_target, bool dynamic)
      : sensor_(sensor) {
    one_.kind = {observations.kind[i]};
    one_.geometry = {observations.geometry[i]};
    one_.sqrt_information = {observations.sqrt_information[i]};
    one_.target = {0};
    if (!observations.extras.empty()) one_.extras = {observations.extras[i]};
    one_.frames = {observations.frames[observations.target[i]]};
    one_.has_motion = observations.has_motion;
    store_ = MakeCosts(one_.kind[0], adjusted_target, 1, &one_, &sensor_, dynamic);
    store_->Add(0, nullptr);
    set_num_residuals((*store_)[0].num_residuals());
    *mutable_parameter_block_sizes() = (*store_)[0].parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return (*store_)[0].Evaluate(parameters, residuals, jacobians);
  }

 private:
  PreparedObservations one_;
  SensorBlock sensor_;
  std::unique_ptr<ObservationCosts> store_;
};

}  // namespace

std::unique_ptr<ObservationCosts> MakeObservationCosts(ObservationKind kind, bool adjusted_target,
                                                       std::size_t capacity, const PreparedObservations* observations,
                                                       const SensorBlock* sensor) {
  return MakeCosts(kind, adjusted_target, capacity, observations, sensor, /*dynamic=*/false);
}

ceres::CostFunction* MakeObservationCost(const PreparedObservations& observations, std::size_t i,
                                         const SensorBlock& sensor, bool adjusted_target, bool dynamic) {
  return new SelfContainedCost(observations, i, sensor, adjusted_target, dynamic);
}

}  // namespace eocal::calib
