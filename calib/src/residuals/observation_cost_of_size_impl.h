// The costs of a sensor block of K free terms, every kind: instantiated in
// the generated observation_cost_of_size_K.cc, one unit per K.
#pragma once

#include <memory>

#include "residuals/observation_cost_impl.h"

namespace eocal::calib::internal {

/// Storage for costs of a block of K free terms (K a fixed size).
template <int K>
std::unique_ptr<ObservationCosts> MakeObservationCostsOfSize(ObservationKind kind, bool adjusted, std::size_t capacity,
                                                             const PreparedObservations* observations,
                                                             const SensorBlock* sensor) {
  return VisitKind(kind, [&]<class Kind>(Kind) -> std::unique_ptr<ObservationCosts> {
    auto make = [&]<bool kAdjusted>() -> std::unique_ptr<ObservationCosts> {
      using Cost = SizedObservationCost<Kind, K, kAdjusted>;
      return std::make_unique<CostStore<Cost>>(
          capacity, [observations, sensor](Cost* at, std::size_t i, const std::vector<char>* excluded) {
            std::construct_at(at, observations, sensor, i, excluded);
          });
    };
    return adjusted ? make.template operator()<true>() : make.template operator()<false>();
  });
}

}  // namespace eocal::calib::internal
