// The calibration pipeline, stage by stage: every caller (calibrate, a Monte
// Carlo study's trials, a report's convergence, the plan) runs the same
// stages and differs only in their options and in what it reads out.
//
//   inputs -> SplitRoutes (solve and held-out sets)
//          -> RefuseUndeterminedGeometry
//          -> PrepareSolve: the seed (the paper's linear estimate of the
//             control points' observations; tie targets placed with it) and
//             the problem of blocks the bundle solves (the solve set's
//             observations, whitened by their propagated noise)
//          -> EstimateNonlinear (estimators/nonlinear_estimator.h): the
//             robust solve with rejection rounds, and the covariance asked for
//          -> checks (checks/: observability, model check, outliers)
//
// pipeline/calibrate.h runs them all with the warnings a user reads;
// simulate/monte_carlo.h and pipeline/convergence.h run the first four.
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "eocal/calib/estimators/linear_estimator.h"
#include "eocal/calib/pipeline/tie_targets.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/residuals/prepared_observations.h"
#include "eocal/calib/sensor_config.h"

namespace eocal::calib {

/// The work could not be done: geometry that determines nothing, or a
/// solver that failed (exit status 1). The message says why and what to do.
class CalibrationError : public std::runtime_error {
 public:
  explicit CalibrationError(const std::string& message) : std::runtime_error(message) {}
};

enum class Method { kLinear, kNonlinear, kBoth };

/// "linear", "nonlinear", "both".
const char* MethodName(Method method);

/// The paper's advice on what to fly (its section 4), for refusals.
extern const char* const kWhatToFly;

/// Indices into a problem's observations.
struct ObservationSets {
  std::vector<std::size_t> solve;    ///< what the terms are solved from
  std::vector<std::size_t> holdout;  ///< the held-out routes: validation only
};

/// The problem has a tie target.
bool HasTieTargets(const CalibrationProblem& problem);

/// The observations of `set` whose target is a control point, not a tie
/// target: what validation compares with.
std::vector<std::size_t> ControlPointSightings(const CalibrationProblem& problem, const std::vector<std::size_t>& set);

/// Stage 1. Every observation of a route in `holdout_routes` is held out,
/// the rest solve. InputError when a route has no observation.
ObservationSets SplitRoutes(const CalibrationProblem& problem, const std::vector<std::string>& holdout_routes);

/// Stage 2. Refuses (CalibrationError, with what to fly) a solve set that
/// cannot determine the free terms: fewer observations than they need, or
/// fewer than 3 distinct platform poses; InputError for nothing to
/// estimate, the linear method asked for other terms than the five angles,
/// or a term that needs the motion columns where the problem has none.
void RefuseUndeterminedGeometry(const CalibrationProblem& problem, const std::vector<std::size_t>& solve,
                                const SensorConfig& config, Method method);

struct SeedOptions {
  LinearOptions linear;
  /// The linear estimate's own covariance (its sandwich, for reporting it
  /// as an estimate); a study's trials and a report's prefixes need only
  /// its values.
  bool linear_covariance = true;
  TieTargetOptions ties;
  /// Refuse (CalibrationError) a seed that determines nothing (no angle,
  /// a linear estimate that is not finite, every tie target left out) and
  /// geometry that is undetermined once the tie targets left out are gone:
  /// calibrate and a report's prefixes do; a study's trials take what
  /// there is.
  bool refuse = true;
  /// Threads of the passes over the observations.
  int num_threads = 1;
};

/// Where the nonlinear solve starts.
struct Seed {
  /// The paper's linear estimate of the five angles, the other terms held,
  /// from the control points' observations of the solve set: computed when
  /// an angle is free and there are such observations.
  LinearSummary linear;
  bool linear_computed = false;
  /// It determines all five angles (rank 5, finite): the solve starts from
  /// it. (Without tie targets the solve starts from it whatever its rank:
  /// its minimum-norm solution leaves what it cannot tell at zero.)
  bool linear_sound = false;
  /// Every term: the free angles from the linear estimate when the solve
  /// starts there, the rest at the configured values.
  geo::SensorVector values = geo::SensorVector::Zero();
  /// Every tie target, placed from its observations with `values`; the ones
  /// with a reason in left_out are not solved for.
  std::vector<TiePlacement> ties;
};

/// What the bundle solves: the seed, and the solve set's observations with
/// the tie targets placed (a copy only when routes are held out or tie
/// targets are placed), prepared with their propagated noise.
struct SolveInputs {
  Seed seed;
  /// The solve set's problem (observation i is sets.solve[i] of the input).
  const CalibrationProblem& problem() const { return owned_ ? *owned_ : *input_; }
  std::shared_ptr<const PreparedObservations> observations;

  std::shared_ptr<const CalibrationProblem> owned_;
  const CalibrationProblem* input_ = nullptr;
};

/// Stage 3. The seed and the solve's observations, for the terms `config`
/// with the noise `noise` propagated at NoisePropagatedAt(config.values).
/// Tie targets left out leave `sets` (solve and held out).
SolveInputs PrepareSolve(const CalibrationProblem& problem, ObservationSets& sets, const SensorConfig& config,
                         const SightingNoise& noise, const SeedOptions& options);

}  // namespace eocal::calib
