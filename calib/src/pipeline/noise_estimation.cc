#include "eocal/calib/pipeline/noise_estimation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace eocal::calib {

namespace {

std::string Format(const char* format, double a, double b = 0) {
  char text[96];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

// The kept sightings of a calibration, in its solve set's indexing.
std::vector<bool> KeptInSolveSet(const CalibrationResult& r) {
  const NonlinearSummary& nonlinear = *r.nonlinear_summary;
  std::vector<bool> kept = nonlinear.used;
  if (kept.size() != r.solve_set.size()) kept.assign(r.solve_set.size(), true);
  for (const Outlier& o : nonlinear.outliers) {
    const auto at = std::lower_bound(r.solve_set.begin(), r.solve_set.end(), o.observation);
    if (at != r.solve_set.end() && *at == o.observation) kept[at - r.solve_set.begin()] = false;
  }
  return kept;
}

// The largest change a round's factors make (|log| of each determined one).
double LargestChange(const NoiseComponents& c) {
  double largest = 0;
  for (const NoiseComponent& g : c.groups) {
    largest = std::max({largest, std::abs(std::log(g.sigma_factor)), std::abs(std::log(g.tau_factor))});
  }
  return largest;
}

// A round's factors into the flight's: the factors compound over the
// rounds; the std and what is determined are the last round's.
void Compound(NoiseComponents& total, const NoiseComponents& step, bool first) {
  for (int g = 0; g < kNoiseGroups; ++g) {
    NoiseComponent& t = total.groups[g];
    const NoiseComponent& s = step.groups[g];
    t.present = s.present;
    t.correlated = s.correlated;
    t.determined = s.determined;
    t.tau_determined = s.tau_determined;
    t.sigma_factor *= s.sigma_factor;
    t.tau_factor *= s.tau_factor;
    t.sigma_factor_std = t.sigma_factor * (s.sigma_factor_std / s.sigma_factor);
    t.tau_factor_std = t.tau_factor * (s.tau_factor_std / s.tau_factor);
  }
  total.minus_two_log_likelihood = step.minus_two_log_likelihood;
  if (first) total.minus_two_log_likelihood_given = step.minus_two_log_likelihood_given;
  total.observations = step.observations;
  total.ties_restricted = step.ties_restricted;
  total.iterations += step.iterations;
}

// What was estimated and what the flight did not determine, first among
// the warnings.
void WarnNoiseEstimate(const NoiseEstimation& e, const NoiseEstimationOptions& estimation,
                       std::vector<std::string>& w) {
  std::vector<std::string> said;
  said.push_back("the noise was estimated from the flight (--estimate-noise, restricted maximum likelihood over " +
                 std::to_string(e.components.observations) + " sightings, " + std::to_string(e.rounds) +
                 " rounds): " + DescribeNoiseEstimate(e) + "; every std here is under it");
  if (!e.failure.empty()) {
    said.push_back("the noise estimate stopped short: " + e.failure +
                   "; the final solve used the noise of the last round that worked");
  } else if (!e.converged) {
    said.push_back("the noise estimate did not settle within " + std::to_string(estimation.max_rounds) +
                   " rounds (a factor still moved by more than " +
                   Format("%.0f %%", 100 * estimation.converged_change) +
                   "): the flight hardly separates the groups; read their std and correlation with care");
  }
  for (const NoiseComponent& g : e.components.groups) {
    if (g.present && !g.determined) {
      said.push_back(std::string("the flight does not determine the ") + NoiseGroupKey(g.group) +
                     " noise (the std of its factor's log is above " +
                     Format("%.2f", estimation.components.undetermined_log_std) +
                     "): it is held at the noise file's");
    }
    if (g.correlated && estimation.components.estimate_correlation_times && !g.tau_determined) {
      said.push_back(std::string("the flight does not determine the ") + NoiseGroupKey(g.group) +
                     " correlation time (too few correlation times flown): it is held at the noise file's");
    }
  }
  if (!e.components.ties_restricted) {
    said.push_back("with this many tie targets the noise estimate held them at their solved positions (the "
                   "likelihood is restricted over the sensor terms only)");
  }
  w.insert(w.begin(), said.begin(), said.end());
}

}  // namespace

CalibrationWithEstimatedNoise CalibrateEstimatingNoise(const CalibrationProblem& problem,
                                                       const CalibrateOptions& options,
                                                       const NoiseEstimationOptions& estimation) {
  CalibrationWithEstimatedNoise out;
  NoiseEstimation& e = out.estimate;
  // With per-row sigmas the rows are scaled as the noise file is: a copy.
  std::optional<CalibrationProblem> scaled;
  if (!problem.row_sigma.empty()) scaled = problem;
  const CalibrationProblem& current = scaled ? *scaled : problem;

  CalibrateOptions round = options;
  round.check_model = false;  // the rounds only need the solution
  for (int g = 0; g < kNoiseGroups; ++g) e.components.groups[g].group = kNoiseGroupOrder[g];
  std::array<bool, kNoiseGroups + 2> held{};
  for (e.rounds = 1; e.rounds <= estimation.max_rounds; ++e.rounds) {
    const CalibrationResult r = Calibrate(current, round);
    if (!r.nonlinear || !r.nonlinear_failure.empty() || !r.nonlinear_summary) {
      e.failure = "the solve of round " + std::to_string(e.rounds) + " failed" +
                  (r.nonlinear_failure.empty() ? std::string() : " (" + r.nonlinear_failure + ")");
      break;
    }
    NoiseComponentInputs in;
    in.problem = &r.solve_inputs.problem();
    in.observations = r.solve_inputs.observations;
    in.config = round.sensor;
    in.values = r.nonlinear_summary->values;
    in.target_offsets = r.nonlinear_summary->target_offsets;
    in.kept = KeptInSolveSet(r);
    in.noise = round.noise;
    in.at = NoisePropagatedAt(round.sensor.values);
    in.default_prior_sizes = round.nonlinear.default_prior_sizes;
    in.num_threads = round.nonlinear.num_threads;
    in.held = held;
    const NoiseComponents step = EstimateNoiseComponents(in, estimation.components);
    if (!step.failure.empty()) {
      e.failure = "round " + std::to_string(e.rounds) + ": " + step.failure;
      break;
    }
    Compound(e.components, step, e.rounds == 1);
    // What this round found undetermined stays held in the next.
    for (int g = 0; g < kNoiseGroups; ++g) {
      held[g] = held[g] || (step.groups[g].present && !step.groups[g].determined);
      if (g < 2) held[kNoiseGroups + g] = held[kNoiseGroups + g] || (step.groups[g].correlated && !step.groups[g].tau_determined);
    }
    round.noise = ScaledNoise(round.noise, step);
    if (scaled) ScaleRowSigmas(*scaled, step);
    if (LargestChange(step) <= estimation.converged_change) {
      e.converged = true;
      break;
    }
  }
  e.rounds = std::min(e.rounds, estimation.max_rounds);
  e.noise = round.noise;
  out.options = options;
  out.options.noise = round.noise;
  out.result = Calibrate(current, out.options);
  out.result.solve_inputs = SolveInputs{};  // it may refer to the copy, which ends here

  WarnNoiseEstimate(e, estimation, out.result.warnings);
  return out;
}

std::string DescribeNoiseEstimate(const NoiseEstimation& estimate) {
  std::string text;
  for (const NoiseComponent& g : estimate.components.groups) {
    if (!g.present) continue;
    if (!text.empty()) text += ", ";
    text += NoiseGroupKey(g.group);
    text += g.determined ? Format(" sigma x %.3f +/- %.3f", g.sigma_factor, g.sigma_factor_std)
                         : std::string(" held (not determined)");
    if (g.correlated && g.tau_determined) {
      text += Format(", correlation time x %.2f +/- %.2f", g.tau_factor, g.tau_factor_std);
    }
  }
  return text;
}

}  // namespace eocal::calib
