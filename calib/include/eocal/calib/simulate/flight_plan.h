// `eocal plan`: how well a flight plan will determine the free terms, from
// the Fisher information alone, before it is flown.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "eocal/calib/checks/observability.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/geo/scenario.h"

namespace eocal::calib {

struct PlanSummary {
  std::size_t solve_sightings = 0, validate_sightings = 0, dropped_by_gimbal_limits = 0;
  ParameterLayout layout;              ///< the terms planned for, the order of the matrices
  Eigen::MatrixXd information;         ///< of the solve set, at the true terms
  Eigen::VectorXd predicted_std;       ///< sqrt of the Cramer-Rao bound's diagonal (internal units)
  /// With noise correlated in time: the same as if every error were
  /// independent (what a solve that ignores the correlation would claim;
  /// empty otherwise). More sightings per pass shrink it; only more passes,
  /// further apart than the correlation times, shrink predicted_std.
  Eigen::VectorXd predicted_std_if_white;
  Eigen::MatrixXd correlation;
  Observability observability;
  /// What to add to the plan, one sentence per poorly separated set.
  std::vector<std::string> hints;
};

/// Plans the solve routes of `scenario` flown with `seed` (which draws the
/// attitude's slowly varying part) and the scenario's noise model, for the
/// free terms of `layout`, at the scenario's truth.
PlanSummary PlanFlight(const geo::Scenario& scenario, std::uint64_t seed,
                       const ObservabilityOptions& options = {},
                       const ParameterLayout& layout = ParameterLayout::PaperAngles());

/// The planner's advice for the weak directions of `o`.
std::vector<std::string> HintsFor(const Observability& o);
/// The planner's advice for a set of terms the flight does not separate.
std::vector<std::string> HintsForTerms(const std::vector<geo::Term>& involved);

}  // namespace eocal::calib
