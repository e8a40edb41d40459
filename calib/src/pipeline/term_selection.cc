#include "eocal/calib/pipeline/term_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "eocal/calib/checks/chi_square.h"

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

// The terms left out of `after`'s model that `added` cannot be told from,
// from the model checks before and after it was added.
std::vector<TermAlias> AliasesOf(const ModelCheck& before, const ModelCheck& after, geo::Term added, double bound) {
  std::vector<TermAlias> aliases;
  if (!(after.threshold_p > 0)) return aliases;
  const double critical = ChiSquareQuantileAbove(after.threshold_p, 1);
  // The one-step std is sqrt(f / V), f the variance factor of the model
  // before k: a model missing k has a large f, which is not j's information.
  for (const TermCheck& j : after.terms) {
    const TermCheck* was = before.Of(j.term);
    if (j.term == added || was == nullptr || was->status != TermCheck::Status::kTested) continue;
    if (j.status != TermCheck::Status::kTested && j.status != TermCheck::Status::kConfounded) continue;
    const double r = PartialCorrelation(was->correlation, j.status == TermCheck::Status::kConfounded ? 1.0 : j.correlation);
    const double shift = AliasShiftSigmas(r, was->one_step_std / std::sqrt(std::max(before.variance_factor, 1e-12)),
                                          geo::InfoOf(j.term).typical, critical);  // internal units
    if (shift > bound) aliases.push_back({added, j.term, r, shift});
  }
  return aliases;
}

const ModelCheck& Trusted(const CalibrationResult& r) {
  return r.model_check_all_sightings ? *r.model_check_all_sightings : *r.model_check;
}

// The flagged term with the largest score not refused yet; one too
// correlated with the estimated terms is refused on the way, saying why.
const TermCheck* NextCandidate(const ModelCheck& check, const AutoEstimateOptions& options,
                               std::vector<geo::Term>& refused_terms, std::vector<std::string>& refused) {
  for (const TermCheck* candidate : check.Flagged()) {
    if (std::find(refused_terms.begin(), refused_terms.end(), candidate->term) != refused_terms.end()) continue;
    if (candidate->correlation < options.max_correlation) return candidate;
    refused_terms.push_back(candidate->term);
    refused.push_back(std::string(geo::KeyOf(candidate->term)) + ": called for (score " + Fixed(candidate->score, 1) +
                      ") but its correlation with the estimated terms is " + Fixed(candidate->correlation, 4) +
                      ", most with " + std::string(geo::KeyOf(candidate->most_correlated_with)) + ": not determined");
  }
  return nullptr;
}

// Whether `term` is in a weak direction of `solved`, naming the others in it.
bool InAWeakDirection(const CalibrationResult& solved, geo::Term term, std::string& with) {
  bool confounded = false;
  for (const WeakDirection& w : solved.observability.weak_directions) {
    if (std::find(w.involved.begin(), w.involved.end(), term) == w.involved.end()) continue;
    confounded = true;
    for (const geo::Term t : w.involved) {
      if (t != term) with += (with.empty() ? "" : ", ") + std::string(geo::KeyOf(t));
    }
  }
  return confounded;
}

// The aliases left at the end (one of a term added later is resolved: both
// are estimated), each as a warning.
void WarnAliases(CalibrationResult& result) {
  std::erase_if(result.aliases, [&](const TermAlias& x) { return result.chosen().layout.Contains(x.left_out); });
  for (const TermAlias& x : result.aliases) {
    const geo::TermInfo& j = geo::InfoOf(x.left_out);
    result.warnings.push_back(std::string(geo::KeyOf(x.estimated)) + " holds only if " + std::string(j.key) +
                              " is zero: this flight cannot tell them apart (partial correlation " +
                              Fixed(x.partial_correlation, 3) + "), and " + std::string(j.key) + " at " +
                              FormatTermValue(x.left_out, j.typical) + " would move " +
                              std::string(geo::KeyOf(x.estimated)) + " by " + Fixed(x.shift_sigmas, 1) +
                              " of its std, unseen by the model check");
  }
}

}  // namespace

double PartialCorrelation(double before, double after) {
  const double left_before = 1 - before * before, left_after = 1 - after * after;
  if (!(left_before > 0)) return 0;  // j was not separable before: not k's doing
  return std::sqrt(std::clamp(1 - left_after / left_before, 0.0, 1.0));
}

double AliasShiftSigmas(double r, double one_step_std_j, double size_j, double critical) {
  const double a = std::min(std::abs(r), 1.0);
  const double at_size = one_step_std_j > 0 ? a * size_j / one_step_std_j : 0;
  const double unseen = a < 1 ? std::sqrt(critical) * a / std::sqrt(1 - a * a) : std::numeric_limits<double>::infinity();
  return std::min(at_size, unseen);
}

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
    const TermCheck* chosen = NextCandidate(Trusted(a.result), auto_options, refused_terms, a.refused);
    if (chosen == nullptr) break;
    CalibrateOptions next = options;
    if (options.nonlinear.on_stage) {
      // The step in every stage's name: "auto step 2 (+ range_bias_m): solve".
      const std::string step = "auto step " + std::to_string(a.path.size() + a.refused.size()) + " (+ " +
                               std::string(geo::KeyOf(chosen->term)) + "): ";
      next.nonlinear.on_stage = [step, inner = options.nonlinear.on_stage](const std::string& s) { inner(step + s); };
    }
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
    std::string with;
    if (!solved.nonlinear_failure.empty() || InAWeakDirection(solved, chosen->term, with)) {
      refused_terms.push_back(chosen->term);
      a.refused.push_back(std::string(geo::KeyOf(chosen->term)) + ": called for (score " +
                          Fixed(chosen->score, 1) + ") but, once estimated, poorly separated from " +
                          (with.empty() ? std::string("the others (the solve failed)") : with) + ": not determined");
      continue;
    }
    std::vector<TermAlias> aliases;
    if (a.result.model_check && solved.model_check) {
      aliases = AliasesOf(Trusted(a.result), Trusted(solved), chosen->term, auto_options.alias_warning_sigmas);
    }
    AutoStep step = StepOf(solved);
    step.term = chosen->term;
    step.score = chosen->score;
    step.p_value = chosen->p_value;
    a.path.push_back(step);
    std::vector<TermAlias> kept = std::move(a.result.aliases);
    a.result = std::move(solved);
    kept.insert(kept.end(), aliases.begin(), aliases.end());
    a.result.aliases = std::move(kept);
    next.nonlinear.on_stage = options.nonlinear.on_stage;  // the next step names itself
    options = next;
  }
  a.options = options;
  for (const std::string& r : a.refused) a.result.warnings.push_back("--estimate auto left out " + r);
  WarnAliases(a.result);
  return a;
}

}  // namespace eocal::calib
