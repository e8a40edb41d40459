#include "eocal/calib/pipeline/solve.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "eocal/geo/input_error.h"

namespace eocal::calib {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kLinear:
      return "linear";
    case Method::kNonlinear:
      return "nonlinear";
    case Method::kBoth:
      return "both";
  }
  return "?";
}

const char* const kWhatToFly =
    "fly lines on both sides of each control point, in several headings, and sight it with "
    "gimbal azimuths spread around 45, 135, 225 and 315 degrees (the paper's section 4)";

namespace {

// Poses that differ by less than a metre and a hundredth of a degree are
// one; counted up to `enough`.
std::size_t DistinctPoses(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                          std::size_t enough) {
  std::set<std::array<long long, 8>> poses;
  const double per_rad = 100 * geo::kDegPerRad, per_m_rad = 6.4e6;  // ~1 m of latitude
  for (const std::size_t i : set) {
    const geo::Sighting& s = problem.observations[i].sighting;
    poses.insert({std::llround(s.lat_rad * per_m_rad), std::llround(s.lon_rad * per_m_rad),
                  std::llround(s.height_m), std::llround(s.roll_rad * per_rad),
                  std::llround(s.pitch_rad * per_rad), std::llround(s.yaw_rad * per_rad),
                  std::llround(s.gimbal_azimuth_rad * per_rad),
                  std::llround(s.gimbal_pitch_rad * per_rad)});
    if (poses.size() >= enough) break;
  }
  return poses.size();
}

// Fewer observations than the free terms need, or fewer than 3 poses.
void RefuseTooFewObservations(const CalibrationProblem& problem, const std::vector<std::size_t>& solve,
                              const ParameterLayout& free) {
  const std::size_t poses = DistinctPoses(problem, solve, 3);
  const std::size_t needed = std::max<std::size_t>(3, (free.size() + 2) / 3);
  if (solve.size() < needed || poses < 3) {
    throw CalibrationError("the solve set has " + std::to_string(solve.size()) + " sightings from " +
                           std::to_string(poses) + " distinct platform poses; " + std::to_string(free.size()) +
                           " terms need at least " + std::to_string(needed) +
                           " sightings from 3 or more different poses, and many more to be determined well: " +
                           kWhatToFly);
  }
}

// Leaves the tie targets marked left out of `set`: their observations go.
void RemoveLeftOut(const CalibrationProblem& problem, const std::vector<TiePlacement>& ties,
                   std::vector<std::size_t>& set) {
  std::vector<char> left_out(problem.targets.size(), 0);
  for (const TiePlacement& t : ties) left_out[t.target] = t.left_out.empty() ? 0 : 1;
  std::erase_if(set, [&](std::size_t i) { return left_out[problem.observations[i].target] != 0; });
}

bool AnyAngleFree(const ParameterLayout& free) {
  return std::any_of(geo::kPaperAngles.begin(), geo::kPaperAngles.end(), [&](geo::Term t) { return free.Contains(t); });
}

// The paper's linear estimate from `problem` (with its covariances, for the
// sandwich, or none), refused where it determines nothing and asked to.
void SeedFromTheLinearEstimate(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
                               const SensorConfig& config, const SeedOptions& options, bool has_ties, Seed& seed) {
  LinearOptions linear = options.linear;
  linear.num_threads = options.num_threads;
  seed.linear = EstimateLinear(problem, covariances, linear, config.values);
  seed.linear_computed = true;
  const bool finite = seed.linear.angles_rad.allFinite();
  // The paper's estimate is of ranged sightings: a flight without a range
  // (angle-only) gives it nothing, and the solve starts from the held
  // values (the installation angles are small: the bundle converges from 0).
  const bool any_ranged = std::any_of(problem.observations.begin(), problem.observations.end(), [](const Observation& o) {
    return o.kind == ObservationKind::kRangedSighting;
  });
  if (!any_ranged) {
    seed.linear_sound = false;
    seed.values = config.values;
    return;
  }
  if (options.refuse && !has_ties && seed.linear.rank == 0) {
    throw CalibrationError("the sightings determine none of the installation angles: " + std::string(kWhatToFly));
  }
  if (options.refuse && !has_ties && !finite) {
    throw CalibrationError("the linear estimate is not finite: the sightings do not determine the angles");
  }
  seed.linear_sound = seed.linear.rank == 5 && seed.linear.covariance_rad2.allFinite() && finite;
  if (!has_ties || seed.linear_sound) seed.values = SeedFromLinear(config, seed.linear.angles_rad);
}

}  // namespace

bool HasTieTargets(const CalibrationProblem& problem) {
  return std::any_of(problem.targets.begin(), problem.targets.end(), [](const Target& p) { return p.is_tie(); });
}

std::vector<std::size_t> ControlPointSightings(const CalibrationProblem& problem, const std::vector<std::size_t>& set) {
  std::vector<std::size_t> control;
  for (const std::size_t i : set) {
    if (!problem.targets[problem.observations[i].target].is_tie()) control.push_back(i);
  }
  return control;
}

ObservationSets SplitRoutes(const CalibrationProblem& problem, const std::vector<std::string>& holdout_routes) {
  for (const std::string& route : holdout_routes) {
    const bool present = std::any_of(problem.observations.begin(), problem.observations.end(),
                                     [&](const Observation& o) { return o.route == route; });
    if (!present) throw InputError("--holdout-routes: no sighting has route '" + route + "'");
  }
  ObservationSets sets;
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const bool held_out = std::find(holdout_routes.begin(), holdout_routes.end(), problem.observations[i].route) !=
                          holdout_routes.end();
    (held_out ? sets.holdout : sets.solve).push_back(i);
  }
  return sets;
}

void RefuseUndeterminedGeometry(const CalibrationProblem& problem, const std::vector<std::size_t>& solve,
                                const SensorConfig& config, Method method) {
  const ParameterLayout& free = config.free;
  if (free.empty()) throw InputError("nothing to estimate: name at least one term");
  if (method == Method::kLinear && !(free == ParameterLayout::PaperAngles())) {
    throw InputError("the linear method (the paper's) estimates exactly the five angles; " + free.Keys() +
                     " needs the nonlinear method");
  }
  if (const std::string why = geo::WhyMotionIsNeeded(geo::TermSetOf(free.terms()), config.values);
      !why.empty() && !problem.has_motion) {
    throw InputError(why +
                     ", which needs the sightings' velocity and attitude rates (the vel_north_mps, vel_east_mps, "
                     "vel_down_mps, roll_rate_dps, pitch_rate_dps, yaw_rate_dps columns)");
  }
  RefuseTooFewObservations(problem, solve, free);
}

SolveInputs PrepareSolve(const CalibrationProblem& problem, ObservationSets& sets, const SensorConfig& config,
                         const SightingNoise& noise, const SeedOptions& options) {
  const bool has_ties = HasTieTargets(problem);
  const geo::SensorVector noise_at = NoisePropagatedAt(config.values);
  const int threads = options.num_threads;
  SolveInputs out;
  Seed& seed = out.seed;
  seed.values = config.values;
  std::vector<Eigen::Matrix3d> covariances;
  // The solve set's problem: a copy only when routes are held out or tie
  // targets are placed.
  auto build = [&] {
    if (sets.holdout.empty() && !has_ties) {
      out.input_ = &problem;
    } else {
      auto owned = std::make_shared<CalibrationProblem>(Subset(problem, sets.solve));
      for (const TiePlacement& t : seed.ties) owned->targets[t.target].position = t.position;
      out.owned_ = std::move(owned);
    }
    covariances = ObservationCovariances(out.problem(), noise, noise_at, threads);
  };
  if (!has_ties) build();
  // With tie targets, from the control points' observations alone, when
  // there are any (tie targets have no position to linearise against).
  if (AnyAngleFree(config.free)) {
    if (!has_ties) {
      SeedFromTheLinearEstimate(out.problem(), options.linear_covariance ? covariances : std::vector<Eigen::Matrix3d>{},
                                config, options, false, seed);
    } else if (const std::vector<std::size_t> control = ControlPointSightings(problem, sets.solve); !control.empty()) {
      const CalibrationProblem control_only = Subset(problem, control);
      SeedFromTheLinearEstimate(control_only,
                                options.linear_covariance
                                    ? ObservationCovariances(control_only, noise, noise_at, threads)
                                    : std::vector<Eigen::Matrix3d>{},
                                config, options, true, seed);
    }
  }
  if (has_ties) {
    // Placed with the seed; the ones left out take their observations with them.
    seed.ties = PlaceTieTargets(problem, sets.solve, seed.values, options.ties);
    RemoveLeftOut(problem, seed.ties, sets.solve);
    RemoveLeftOut(problem, seed.ties, sets.holdout);
    if (options.refuse && sets.solve.empty()) {
      throw CalibrationError("no sighting is left to solve from: every tie target is left out (" +
                             problem.targets[seed.ties.front().target].id + ": " + seed.ties.front().left_out + ")");
    }
    if (options.refuse) RefuseTooFewObservations(problem, sets.solve, config.free);
    build();
  }
  // Noise correlated in time: whitened by its white part, with the chain
  // of POS error states for the rest (residuals/correlated_errors.h). The
  // seed above took each sighting's whole covariance, as if independent.
  out.observations = noise.IsCorrelated() ? PrepareObservations(out.problem(), noise, noise_at, threads)
                                          : PrepareObservations(out.problem(), covariances, threads);
  return out;
}

}  // namespace eocal::calib
