// eocal montecarlo SCENARIO.yaml --trials N [--seed N] [--json summary.json]

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "command.h"
#include "progress_line.h"
#include "eocal/io/prior_file.h"
#include "term_list.h"
#include "eocal/calib/simulate/monte_carlo.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/scenario_file.h"
#include "report/monte_carlo_report.h"
#include "statistics_output.h"

namespace eocal::apps {
namespace {

struct MonteCarloCommandOptions {
  std::string scenario_path, json_path, report_path;
  int trials = 100;
  std::optional<std::uint64_t> seed;
  int threads = 0;
  std::vector<std::string> estimate;  // empty: the five angles
  std::string model_path;             // the held terms' values; empty: zero
};

// Per free term in its file unit, keyed by the term's key.
nlohmann::json InFileUnits(const calib::ParameterLayout& layout, const Eigen::VectorXd& internal) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < layout.size(); ++i) {
    const geo::TermInfo& info = geo::InfoOf(layout.term(i));
    j[std::string(info.key)] = internal[i] / info.internal_per_file_unit;
  }
  return j;
}

// The paper's angles among the free terms, in degrees (docs/formats.md's *_deg keys).
nlohmann::json AnglesDeg(const calib::ParameterLayout& layout, const Eigen::VectorXd& internal) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < layout.size(); ++i) {
    const geo::TermInfo& info = geo::InfoOf(layout.term(i));
    if (info.paper_angle) j[std::string(info.key)] = internal[i] * geo::kDegPerRad;
  }
  return j;
}

nlohmann::json EstimatorJson(const calib::ParameterLayout& layout, const calib::EstimatorStatistics& s) {
  return {{"rmse_deg", AnglesDeg(layout, s.rmse)},
          {"bias_deg", AnglesDeg(layout, s.bias)},
          {"std_deg", AnglesDeg(layout, s.std)},
          {"rmse", InFileUnits(layout, s.rmse)},
          {"bias", InFileUnits(layout, s.bias)},
          {"std", InFileUnits(layout, s.std)},
          {"failures", s.failures}};
}

void PrintEstimator(const char* name, const calib::EstimatorStatistics& s,
                    const calib::MonteCarloSummary& m) {
  std::printf("\n  %s%s\n", name,
              s.failures ? (" (" + std::to_string(s.failures) + " failed trials left out)").c_str() : "");
  std::printf("  %-24s %10s %10s %10s %10s %11s %9s\n", "term (unit)", "truth", "bias", "std", "RMSE",
              "sqrt(CRLB)", "RMSE/CRLB");
  for (int i = 0; i < m.layout.size(); ++i) {
    const geo::TermInfo& info = geo::InfoOf(m.layout.term(i));
    const double f = 1 / info.internal_per_file_unit;
    const int d = info.decimals;
    std::printf("  %-24s %10.*f %10.*f %10.*f %10.*f %11.*f %9.2f\n",
                (std::string(info.key) + " (" + std::string(info.unit) + ")").c_str(), d,
                geo::At(m.truth, info.term) * f, d, s.bias[i] * f, d, s.std[i] * f, d, s.rmse[i] * f, d,
                m.crlb_std[i] * f, m.crlb_std[i] > 0 ? s.rmse[i] / m.crlb_std[i] : 0.0);
  }
}

int RunMonteCarlo(const MonteCarloCommandOptions& options) {
  for (const std::string& output : {options.json_path, options.report_path}) {
    if (!output.empty()) io::RefuseOutputOverInput(output, {options.scenario_path, options.model_path});
  }
  const geo::Scenario scenario = io::ReadScenarioFile(options.scenario_path);
  calib::MonteCarloOptions mc;
  mc.trials = options.trials;
  mc.seed = options.seed.value_or(scenario.seed);
  mc.threads = options.threads;
  if (!options.estimate.empty()) mc.sensor.free = calib::ParameterLayout(ParseTermList(options.estimate, "--estimate"));
  if (!options.model_path.empty()) mc.sensor.values = io::ReadModelValues(options.model_path);
  if (isatty(STDERR_FILENO) && !Quiet()) {
    mc.progress = [](int done, int total) {
      constexpr int kWidth = 40;
      const int filled = total > 0 ? kWidth * done / total : kWidth;
      std::fprintf(stderr, "\r  [%s%s] %d/%d trials", std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, ' ').c_str(), done, total);
      if (done == total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  }
  const calib::MonteCarloSummary m = calib::RunMonteCarlo(scenario, mc);

  std::printf("Monte Carlo of %s: %d trials (seed %llu), %zu sightings to solve, %zu to validate",
              options.scenario_path.c_str(), m.trials, static_cast<unsigned long long>(mc.seed),
              m.solve_sightings, m.validate_sightings);
  if (m.dropped_by_gimbal_limits) std::printf(", %zu past the gimbal limits", m.dropped_by_gimbal_limits);
  std::printf("\neach term in its unit; sqrt(CRLB): the Cramer-Rao bound for this geometry and noise\n");
  if (m.linear) PrintEstimator("linear (the paper's)", *m.linear, m);
  PrintEstimator("nonlinear (no loss)", m.nonlinear, m);
  PrintEstimator("nonlinear (huber)", m.nonlinear_huber, m);
  std::printf("\n  huber's reported std against its spread: mean Mahalanobis^2 %.2f (honest: %d), "
              "95 %% coverage %.3f (honest: 0.95)\n",
              m.huber_reported.mean_mahalanobis2, m.layout.size(), m.huber_reported.coverage_95);
  std::printf("\ngeo-location on the %s, averaged over the trials, nonlinear (huber):\n",
              m.statistics_on_validation_routes ? "validation routes" : "solve routes (no validation route)");
  std::fflush(stdout);
  std::cout << StatisticsTable(m.before, m.after_nonlinear_huber);
  std::printf("  after, linear estimate: RMS %.2f m, |mean| %.2f m\n", m.after_linear.rms_m,
              m.after_linear.mean_m);
  if (!m.convergence_sightings.empty()) {
    std::printf("\nconvergence (linear estimate, RMSE in degrees) as sightings are added in time order\n");
    std::printf("  %9s", "sightings");
    for (const geo::Term t : m.layout.terms()) std::printf(" %14s", std::string(geo::KeyOf(t)).c_str());
    std::printf("\n");
    for (std::size_t k = 0; k < m.convergence_sightings.size(); ++k) {
      std::printf("  %9zu", m.convergence_sightings[k]);
      for (int i = 0; i < m.layout.size(); ++i) {
        std::printf(" %14.4f", m.convergence_rmse[k][i] * geo::kDegPerRad);
      }
      std::printf("\n");
    }
  }
  std::fflush(stdout);

  if (!options.json_path.empty()) {
    nlohmann::json json;
    json["trials"] = m.trials;
    json["seed"] = mc.seed;
    json["solve_sightings"] = m.solve_sightings;
    json["validate_sightings"] = m.validate_sightings;
    json["dropped_by_gimbal_limits"] = m.dropped_by_gimbal_limits;
    json["estimated"] = nlohmann::json::array();
    for (const geo::Term t : m.layout.terms()) json["estimated"].push_back(std::string(geo::KeyOf(t)));
    json["truth_deg"] = AnglesDeg(m.layout, m.layout.Gather(m.truth));
    json["truth"] = InFileUnits(m.layout, m.layout.Gather(m.truth));
    json["crlb_std_deg"] = AnglesDeg(m.layout, m.crlb_std);
    json["crlb_std"] = InFileUnits(m.layout, m.crlb_std);
    if (m.linear) json["estimators"]["linear"] = EstimatorJson(m.layout, *m.linear);
    json["estimators"]["nonlinear"] = EstimatorJson(m.layout, m.nonlinear);
    json["estimators"]["nonlinear_huber"] = EstimatorJson(m.layout, m.nonlinear_huber);
    json["estimators"]["nonlinear_huber"]["reported_std"] = InFileUnits(m.layout, m.huber_reported.mean_std);
    json["estimators"]["nonlinear_huber"]["mean_mahalanobis2"] = m.huber_reported.mean_mahalanobis2;
    json["estimators"]["nonlinear_huber"]["coverage_95"] = m.huber_reported.coverage_95;
    json["validation"]["on_validation_routes"] = m.statistics_on_validation_routes;
    json["validation"]["before"] = StatisticsJson(m.before);
    json["validation"]["after_linear"] = StatisticsJson(m.after_linear);
    json["validation"]["after_nonlinear"] = StatisticsJson(m.after_nonlinear);
    json["validation"]["after_nonlinear_huber"] = StatisticsJson(m.after_nonlinear_huber);
    json["convergence"]["sightings"] = m.convergence_sightings;
    for (int i = 0; i < m.layout.size(); ++i) {
      nlohmann::json series = nlohmann::json::array();
      for (const auto& r : m.convergence_rmse) series.push_back(r[i] * geo::kDegPerRad);
      json["convergence"]["linear_rmse_deg"][std::string(geo::KeyOf(m.layout.term(i)))] = series;
    }
    io::WriteFileAtomically(options.json_path, json.dump(2) + "\n");
  }
  if (!options.report_path.empty()) {
    io::WriteFileAtomically(options.report_path, MonteCarloReportHtml(options.scenario_path, m));
    std::printf("report written to %s\n", options.report_path.c_str());
  }
  return 0;
}

}  // namespace

Command AddMonteCarloCommand(CLI::App& app) {
  auto options = std::make_shared<MonteCarloCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "montecarlo",
      "Fly a scenario many times with fresh noise and compare each estimator (linear,\n"
      "nonlinear, nonlinear with huber) with the truth and the Cramer-Rao bound.");
  sub->add_option("scenario", options->scenario_path, "scenario YAML (format eocal-scenario/1)")
      ->required();
  sub->add_option("--trials", options->trials, "number of noisy flights")
      ->required()
      ->check(CLI::Range(1, 10000000));
  sub->add_option("--seed", options->seed,
                  "seed (default: the scenario's); trial t uses (seed, t), whatever the threads");
  sub->add_option("--estimate", options->estimate,
                  "the terms each trial estimates, KEY,KEY,... of " + AllTermKeys() + " (default: the five angles)")
      ->delimiter(',');
  sub->add_option("--model", options->model_path,
                  "a calibration, prior or truth file: the values the terms not estimated are held at (default 0)");
  sub->add_option("--threads", options->threads, "worker threads (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--json", options->json_path,
                  "also write the summary as JSON: trials, crlb_std_deg, estimators.{linear, "
                  "nonlinear, nonlinear_huber}.{rmse_deg, bias_deg, std_deg}, validation, "
                  "convergence");
  sub->add_option("--report", options->report_path,
                  "also write an HTML page of the study: each estimate's distribution against the truth "
                  "and the Cramer-Rao bound, the estimators' table, validation, convergence");
  return {sub, [options] { return RunMonteCarlo(*options); }};
}

}  // namespace eocal::apps
