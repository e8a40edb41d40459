#include "eocal/calib/flight_plan.h"

#include <algorithm>

#include "eocal/calib/fisher_information.h"
#include "eocal/calib/flight_simulation.h"
#include "eocal/calib/noise_model.h"

namespace eocal::calib {
namespace {

bool Involves(const WeakDirection& w, geo::Term p) {
  return std::find(w.involved.begin(), w.involved.end(), p) != w.involved.end();
}

}  // namespace

std::vector<std::string> HintsFor(const Observability& o) {
  std::vector<std::string> hints;
  for (const WeakDirection& w : o.weak_directions) {
    if (Involves(w, geo::Term::kPosYaw) && Involves(w, geo::Term::kGimbalAzimuth)) {
      hints.push_back(
          "pos_yaw and gimbal_azimuth separate only when the body tilts: add banked turns "
          "(orbits, both directions) or climbs and descents while sighting the point");
    }
    if (Involves(w, geo::Term::kGimbalPitch) &&
        (Involves(w, geo::Term::kPosPitch) || Involves(w, geo::Term::kPosRoll))) {
      hints.push_back(
          "gimbal_pitch is a rotation about the body's pitch axis, which on one heading is a "
          "fixed mix of the POS pitch and roll axes: fly a second heading at right angles");
    }
    if (w.involved.size() <= 1 || hints.empty()) {
      hints.push_back(
          "sight each control point from both sides, with gimbal azimuths spread around 45, 135, "
          "225 and 315 degrees (the paper's section 4)");
    }
  }
  std::sort(hints.begin(), hints.end());
  hints.erase(std::unique(hints.begin(), hints.end()), hints.end());
  return hints;
}

PlanSummary PlanFlight(const geo::Scenario& scenario, std::uint64_t seed,
                       const ObservabilityOptions& options, const ParameterLayout& layout) {
  const SimulatedFlight flight = FlyScenario(scenario, seed);
  PlanSummary plan;
  plan.dropped_by_gimbal_limits = flight.dropped_by_gimbal_limits;
  CalibrationProblem solve;
  solve.control_points = flight.problem.control_points;
  solve.has_motion = flight.problem.has_motion;
  for (const std::size_t i : ObservationsFor(flight, false)) {
    solve.observations.push_back(flight.problem.observations[i]);
  }
  plan.solve_sightings = solve.observations.size();
  plan.validate_sightings = flight.problem.observations.size() - plan.solve_sightings;
  plan.layout = layout;
  plan.information = FisherInformation(solve, SightingCovariances(solve, scenario.noise),
                                       SensorConfig{layout, scenario.truth});
  plan.observability = AnalyseObservability(plan.information, layout, scenario.truth, options);
  plan.predicted_std = plan.observability.covariance.diagonal().cwiseSqrt();
  plan.correlation = plan.observability.correlation;
  plan.hints = HintsFor(plan.observability);
  return plan;
}

}  // namespace eocal::calib
