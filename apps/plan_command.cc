// eocal plan SCENARIO.yaml [--json plan.json]

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "command.h"
#include "eocal/calib/targets/target_uncertainty.h"
#include "term_list.h"
#include "eocal/calib/simulate/flight_plan.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/scenario_file.h"

namespace eocal::apps {
namespace {

struct PlanOptions {
  std::string scenario_path, json_path;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> estimate;  // empty: the five angles
};

int RunPlan(const PlanOptions& options) {
  if (!options.json_path.empty()) io::RefuseOutputOverInput(options.json_path, {options.scenario_path});
  const geo::Scenario scenario = io::ReadScenarioFile(options.scenario_path);
  const calib::PlanSummary plan =
      calib::PlanFlight(scenario, options.seed.value_or(scenario.seed), {},
                        options.estimate.empty() ? calib::ParameterLayout::PaperAngles()
                                                 : calib::ParameterLayout(ParseTermList(options.estimate, "--estimate")));

  std::printf("plan of %s: %zu sightings to solve, %zu to validate", options.scenario_path.c_str(),
              plan.solve_sightings, plan.validate_sightings);
  if (plan.dropped_by_gimbal_limits) std::printf(", %zu past the gimbal limits", plan.dropped_by_gimbal_limits);
  const calib::ParameterLayout& layout = plan.layout;
  const bool correlated = plan.predicted_std_if_white.size() > 0;
  std::printf("\n\n  predicted 1-sigma (Cramer-Rao bound)%s\n",
              correlated ? "; beside it, as if the errors were independent: what a solve that ignores the\n"
                           "  scenario's correlation times would claim (more sightings per pass shrink it far more than the honest one)"
                         : "");
  for (int i = 0; i < layout.size(); ++i) {
    const geo::TermInfo& info = geo::InfoOf(layout.term(i));
    std::printf("  %-16s %9.*f %s", std::string(info.key).c_str(), info.decimals,
                plan.predicted_std[i] / info.internal_per_file_unit, std::string(info.unit).c_str());
    if (correlated) {
      std::printf("   if white %9.*f %s (%.1fx too small)", info.decimals,
                  plan.predicted_std_if_white[i] / info.internal_per_file_unit, std::string(info.unit).c_str(),
                  plan.predicted_std[i] / plan.predicted_std_if_white[i]);
    }
    std::printf("\n");
  }
  // What the planned calibration will give a target: one sighting at the
  // scenario's noise, the calibration's error at the bound.
  const calib::TargetUncertainty uncertainty(scenario.truth, scenario.noise, layout,
                                             plan.observability.covariance);
  std::vector<calib::PredictedTargetError> predicted;
  for (const double range_m : {2000.0, 5000.0, 10000.0}) predicted.push_back(calib::PredictTargetError(uncertainty, range_m));
  std::printf("\n  predicted target error, one sighting at the scenario's noise, level, gimbal pitch 45 deg (the\n"
              "  worst heading and gimbal azimuth); the calibration's part alone is the floor for a stationary\n"
              "  target however often it is sighted\n");
  std::printf("  %-12s %10s %10s %18s %18s\n", "slant range", "CE90", "LE90", "calibration CE90", "calibration LE90");
  for (const calib::PredictedTargetError& p : predicted) {
    std::printf("  %9.0f m %8.2f m %8.2f m %16.3f m %16.3f m\n", p.range_m, p.ce90_m, p.le90_m, p.calibration_ce90_m,
                p.calibration_le90_m);
  }
  std::printf("\n  correlation\n  %-16s", "");
  for (const geo::Term t : layout.terms()) std::printf(" %8.8s", std::string(geo::KeyOf(t)).c_str());
  std::printf("\n");
  for (int i = 0; i < layout.size(); ++i) {
    std::printf("  %-16s", std::string(geo::KeyOf(layout.term(i))).c_str());
    for (int j = 0; j < layout.size(); ++j) std::printf(" %8.3f", plan.correlation(i, j));
    std::printf("\n");
  }
  std::printf("\n  condition number %.3g\n", plan.observability.condition_number);
  std::printf("warnings: %zu\n", plan.observability.warnings.size());
  for (const std::string& w : plan.observability.warnings) std::printf("  - %s\n", w.c_str());
  for (const std::string& h : plan.hints) std::printf("  hint: %s\n", h.c_str());
  std::fflush(stdout);

  if (!options.json_path.empty()) {
    nlohmann::json json;
    json["estimated"] = nlohmann::json::array();
    json["predicted_std_deg"] = nlohmann::json::object();
    json["predicted_std"] = nlohmann::json::object();
    for (int i = 0; i < layout.size(); ++i) {
      const geo::TermInfo& info = geo::InfoOf(layout.term(i));
      json["estimated"].push_back(std::string(info.key));
      if (info.paper_angle) json["predicted_std_deg"][std::string(info.key)] = plan.predicted_std[i] * geo::kDegPerRad;
      json["predicted_std"][std::string(info.key)] = plan.predicted_std[i] / info.internal_per_file_unit;
      if (correlated) {
        json["predicted_std_if_white"][std::string(info.key)] =
            plan.predicted_std_if_white[i] / info.internal_per_file_unit;
      }
    }
    json["correlation"] = nlohmann::json::array();
    for (int i = 0; i < layout.size(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int j = 0; j < layout.size(); ++j) row.push_back(plan.correlation(i, j));
      json["correlation"].push_back(row);
    }
    json["predicted_target_error"] = nlohmann::json::array();
    for (const calib::PredictedTargetError& p : predicted) {
      json["predicted_target_error"].push_back({{"range_m", p.range_m},
                                                {"ce90_m", p.ce90_m},
                                                {"le90_m", p.le90_m},
                                                {"calibration_ce90_m", p.calibration_ce90_m},
                                                {"calibration_le90_m", p.calibration_le90_m}});
    }
    json["warnings"] = plan.observability.warnings;
    json["hints"] = plan.hints;
    json["condition_number"] = std::isfinite(plan.observability.condition_number)
                                   ? nlohmann::json(plan.observability.condition_number)
                                   : nlohmann::json(nullptr);
    json["solve_sightings"] = plan.solve_sightings;
    json["validate_sightings"] = plan.validate_sightings;
    json["dropped_by_gimbal_limits"] = plan.dropped_by_gimbal_limits;
    io::WriteFileAtomically(options.json_path, json.dump(2) + "\n");
  }
  return 0;
}

}  // namespace

Command AddPlanCommand(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Predict, from the Fisher information alone, how well a scenario's solve routes will\n"
      "determine the terms to estimate (default: the five angles): 1-sigma, correlations,\n"
      "poorly separated sets, and what to add to the plan.");
  sub->add_option("scenario", options->scenario_path, "scenario YAML (format eocal-scenario/1)")
      ->required();
  sub->add_option("--json", options->json_path,
                  "also write predicted_std_deg, correlation, warnings and hints as JSON");
  sub->add_option("--seed", options->seed, "seed of the attitude's random part (default: the scenario's)");
  sub->add_option("--estimate", options->estimate,
                  "the terms the calibration will estimate, KEY,KEY,... of " + AllTermKeys() +
                      " (default: the five angles)")
      ->delimiter(',');
  return {sub, [options] { return RunPlan(*options); }};
}

}  // namespace eocal::apps
