#include "eocal/calib/pipeline/term_selection.h"

#include <algorithm>
#include <cstdio>

namespace eocal::calib {
namespace {

AutoStep StepOf(const CalibrationResult& r) {
  AutoStep step;
  step.fit_after = r.chosen().fit_after;
  step.holdout_after = r.chosen().holdout_after;
  step.holdout_n = r.holdout_set.size();
  return step;
}

std::string Fixed(double x, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}

}  // namespace

AutoEstimate EstimateAutomatically(const CalibrationProblem& problem, CalibrateOptions options,
                                   const AutoEstimateOptions& auto_options) {
  AutoEstimate a;
  options.check_model = true;
  options.sensor.free = ParameterLayout::PaperAngles();
  a.result = Calibrate(problem, options);
  AutoStep start = StepOf(a.result);
  start.start = true;
  a.path.push_back(start);
  std::vector<geo::Term> refused_terms;
  for (;;) {
    if (!a.result.model_check || !a.result.nonlinear_failure.empty()) break;
    const ModelCheck& check =
        a.result.model_check_all_sightings ? *a.result.model_check_all_sightings : *a.result.model_check;
    const TermCheck* chosen = nullptr;
    for (const TermCheck* candidate : check.Flagged()) {
      if (std::find(refused_terms.begin(), refused_terms.end(), candidate->term) != refused_terms.end()) continue;
      if (candidate->correlation >= auto_options.max_correlation) {
        refused_terms.push_back(candidate->term);
        a.refused.push_back(std::string(geo::KeyOf(candidate->term)) + ": called for (score " +
                            Fixed(candidate->score, 1) + ") but its correlation with the estimated terms is " +
                            Fixed(candidate->correlation, 4) + ", most with " +
                            std::string(geo::KeyOf(candidate->most_correlated_with)) + ": not determined");
        continue;
      }
      chosen = candidate;
      break;
    }
    if (chosen == nullptr) break;
    CalibrateOptions next = options;
    std::vector<geo::Term> free = a.result.chosen().layout.terms();
    free.push_back(chosen->term);
    next.sensor.free = ParameterLayout(free);
    // Start from the estimate so far and the one-step size of the new term.
    next.sensor.values = a.result.chosen().values;
    geo::At(next.sensor.values, chosen->term) = chosen->one_step_estimate;
    CalibrationResult solved;
    try {
      solved = Calibrate(problem, next);
    } catch (const CalibrationError& e) {
      refused_terms.push_back(chosen->term);
      a.refused.push_back(std::string(geo::KeyOf(chosen->term)) + ": the solve with it failed: " + e.what());
      continue;
    }
    // No new confounded pair: the re-solved term in no weak direction.
    bool confounded = !solved.nonlinear_failure.empty();
    std::string with;
    for (const WeakDirection& w : solved.observability.weak_directions) {
      if (std::find(w.involved.begin(), w.involved.end(), chosen->term) == w.involved.end()) continue;
      confounded = true;
      for (const geo::Term t : w.involved) {
        if (t != chosen->term) with += (with.empty() ? "" : ", ") + std::string(geo::KeyOf(t));
      }
    }
    if (confounded) {
      refused_terms.push_back(chosen->term);
      a.refused.push_back(std::string(geo::KeyOf(chosen->term)) + ": called for (score " +
                          Fixed(chosen->score, 1) + ") but, once estimated, poorly separated from " +
                          (with.empty() ? std::string("the others (the solve failed)") : with) + ": not determined");
      continue;
    }
    AutoStep step = StepOf(solved);
    step.term = chosen->term;
    step.score = chosen->score;
    step.p_value = chosen->p_value;
    a.path.push_back(step);
    a.result = std::move(solved);
    options = next;
  }
  a.options = options;
  for (const std::string& r : a.refused) a.result.warnings.push_back("--estimate auto left out " + r);
  return a;
}

}  // namespace eocal::calib
