// The dynamic-size fallback's costs, every kind: a unit of their own, with
// the fixed sizes' inlining limits (calib/CMakeLists.txt).
#include <memory>

#include "residuals/observation_cost_impl.h"

namespace eocal::calib::internal {

std::unique_ptr<ObservationCosts> MakeDynamicObservationCosts(ObservationKind kind, bool adjusted, std::size_t capacity,
                                                              const PreparedObservations* observations,
                                                              const SensorBlock* sensor) {
  const int k = sensor->layout.size();
  return VisitKind(kind, [&]<class Kind>(Kind) -> std::unique_ptr<ObservationCosts> {
    auto make = [&]<bool kAdjusted>() -> std::unique_ptr<ObservationCosts> {
      using Cost = DynamicObservationCost<Kind, kAdjusted>;
      return std::make_unique<CostStore<Cost>>(
          capacity, [k, observations, sensor](Cost* at, std::size_t i, const std::vector<char>* excluded) {
            std::construct_at(at, k, observations, sensor, i, excluded);
          });
    };
    return adjusted ? make.template operator()<true>() : make.template operator()<false>();
  });
}

}  // namespace eocal::calib::internal
