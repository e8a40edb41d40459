#include "eocal/calib/simulate/flight_plan.h"

#include <algorithm>

#include "eocal/calib/simulate/fisher_information.h"
#include "eocal/calib/simulate/flight_simulation.h"
#include "eocal/calib/residuals/noise_model.h"

namespace eocal::calib {
namespace {

bool Involves(const std::vector<geo::Term>& involved, geo::Term p) {
  return std::find(involved.begin(), involved.end(), p) != involved.end();
}

// The hints for one set of terms not separated, appended to `hints`; the
// generic one when the set is a single term or no hint has been found yet.
void AppendHints(const std::vector<geo::Term>& w, std::vector<std::string>& hints) {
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
  using geo::Term;
  if (Involves(w, Term::kTimeOffset) &&
      std::any_of(geo::kLeverArmTerms.begin(), geo::kLeverArmTerms.end(), [&](Term t) { return Involves(w, t); })) {
    hints.push_back(
        "time_offset_s moves every target by v dt, as a lever arm along the track does: fly the lines at "
        "two speeds (e.g. 40 and 80 m/s), or turns, where the attitude's rates set the latency apart");
  }
  if (Involves(w, Term::kRangeBias) && Involves(w, Term::kRangeScale)) {
    hints.push_back(
        "range_bias_m and range_scale_ppm separate only over ranges that differ: fly two heights or "
        "offsets, so that the slant ranges span a factor of 1.5 or more");
  }
  if (Involves(w, Term::kRangeBias) && Involves(w, Term::kLeverArmZ)) {
    hints.push_back(
        "looking straight down, range_bias_m and lever_arm_z_m both move the target along the body's z axis: "
        "sight the points obliquely (gimbal pitch 30 deg or more from nadir)");
  }
  if (Involves(w, Term::kGimbalPitchIndex) && Involves(w, Term::kGimbalPitch)) {
    hints.push_back(
        "gimbal_pitch_index and gimbal_pitch are one rotation at zero gimbal azimuth: sweep the azimuth "
        "(orbits, or lines with the point abeam on both sides)");
  }
  if (Involves(w, Term::kGimbalCollimation) || Involves(w, Term::kGimbalAxisTilt)) {
    hints.push_back(
        "gimbal_collimation and gimbal_axis_tilt differ with the gimbal pitch (the tilt vanishes at a "
        "horizontal line of sight): sight the points at pitches from near nadir to near the horizon");
  }
  if (w.size() <= 1 || hints.empty()) {
    hints.push_back(
        "sight each control point from both sides, with gimbal azimuths spread around 45, 135, "
        "225 and 315 degrees (the paper's section 4)");
  }
}

void SortedUnique(std::vector<std::string>& hints) {
  std::sort(hints.begin(), hints.end());
  hints.erase(std::unique(hints.begin(), hints.end()), hints.end());
}

}  // namespace

std::vector<std::string> HintsFor(const Observability& o) {
  std::vector<std::string> hints;
  for (const WeakDirection& w : o.weak_directions) AppendHints(w.involved, hints);
  SortedUnique(hints);
  return hints;
}

std::vector<std::string> HintsForTerms(const std::vector<geo::Term>& involved) {
  std::vector<std::string> hints;
  AppendHints(involved, hints);
  SortedUnique(hints);
  return hints;
}

PlanSummary PlanFlight(const geo::Scenario& scenario, std::uint64_t seed,
                       const ObservabilityOptions& options, const ParameterLayout& layout) {
  const SimulatedFlight flight = FlyScenario(scenario, seed);
  PlanSummary plan;
  plan.dropped_by_gimbal_limits = flight.dropped_by_gimbal_limits;
  const CalibrationProblem solve = Subset(flight.problem, ObservationsFor(flight, false));
  plan.solve_sightings = solve.observations.size();
  plan.validate_sightings = flight.problem.observations.size() - plan.solve_sightings;
  plan.layout = layout;
  const SensorConfig at_truth{layout, scenario.truth, {}};
  plan.information = scenario.noise.IsCorrelated()
                         ? FisherInformation(solve, scenario.noise, geo::SensorVector::Zero(), at_truth)
                         : FisherInformation(solve, ObservationCovariances(solve, scenario.noise), at_truth);
  if (scenario.noise.IsCorrelated()) {
    const Eigen::MatrixXd white = FisherInformation(solve, ObservationCovariances(solve, scenario.noise), at_truth);
    plan.predicted_std_if_white =
        AnalyseObservability(white, layout, scenario.truth, options).covariance.diagonal().cwiseSqrt();
  }
  plan.observability = AnalyseObservability(plan.information, layout, scenario.truth, options);
  plan.predicted_std = plan.observability.covariance.diagonal().cwiseSqrt();
  plan.correlation = plan.observability.correlation;
  plan.hints = HintsFor(plan.observability);
  return plan;
}

}  // namespace eocal::calib
