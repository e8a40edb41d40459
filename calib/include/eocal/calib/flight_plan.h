// `eocal plan`: how well a flight plan will determine the five errors,
// from the Fisher information alone, before it is flown.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "eocal/calib/observability.h"
#include "eocal/geo/scenario.h"

namespace eocal::calib {

struct PlanSummary {
  std::size_t solve_sightings = 0, validate_sightings = 0, dropped_by_gimbal_limits = 0;
  Matrix5d information = Matrix5d::Zero();   ///< of the solve set, at the true errors
  Vector5d predicted_std_rad = Vector5d::Zero();  ///< sqrt of the Cramer-Rao bound's diagonal
  Matrix5d correlation = Matrix5d::Identity();
  Observability observability;
  /// What to add to the plan, one sentence per poorly separated pair.
  std::vector<std::string> hints;
};

/// Plans the solve routes of `scenario` flown with `seed` (which draws the
/// attitude's slowly varying part) and the scenario's noise model.
PlanSummary PlanFlight(const geo::Scenario& scenario, std::uint64_t seed,
                       const ObservabilityOptions& options = {});

/// The planner's advice for the weak directions of `o`.
std::vector<std::string> HintsFor(const Observability& o);

}  // namespace eocal::calib
