// eocal simulate SCENARIO.yaml -o DIR [--seed N]

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>

#include "command.h"
#include "eocal/calib/flight_simulation.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/control_points.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"
#include "eocal/io/scenario_file.h"
#include "eocal/io/truth_file.h"
#include "eocal/version.h"

namespace eocal::apps {
namespace {

struct SimulateOptions {
  std::string scenario_path, output_dir;
  std::optional<std::uint64_t> seed;
};

int RunSimulate(const SimulateOptions& options) {
  const geo::Scenario scenario = io::ReadScenarioFile(options.scenario_path);
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  std::error_code ec;
  std::filesystem::create_directories(options.output_dir, ec);
  if (ec || !std::filesystem::is_directory(options.output_dir)) {
    throw InputError(options.output_dir + ": cannot create the output folder: " + ec.message());
  }
  const calib::SimulatedFlight flight = calib::FlyScenario(scenario, seed);
  // Noise from a stream of its own, so that the same seed gives the same files.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 0x5eedu};
  std::mt19937_64 rng(seq);
  const calib::NoisyFlight noisy = calib::AddMeasurementNoise(flight, scenario, rng);

  std::vector<io::Measurement> rows;
  std::set<std::string> solve_routes, validate_routes;
  for (std::size_t i = 0; i < noisy.problem.observations.size(); ++i) {
    const calib::Observation& o = noisy.problem.observations[i];
    io::Measurement m;
    m.sighting = o.sighting;
    m.target_id = noisy.problem.control_points[o.control_point].id;
    m.time_s = o.time_s;
    m.route = o.route;
    rows.push_back(std::move(m));
    (flight.for_validation[i] ? validate_routes : solve_routes).insert(o.route);
  }
  // The control points as surveyed (a point with sigma_m is off by its
  // survey error); the truth file keeps where they are.
  // Tie targets are not surveyed: they are in the truth file only.
  std::vector<io::ControlPoint> points;
  std::size_t ties = 0;
  for (std::size_t k = 0; k < scenario.control_points.size(); ++k) {
    const geo::ScenarioPoint& p = scenario.control_points[k];
    if (p.tie) {
      ++ties;
      continue;
    }
    points.push_back({p.id, noisy.problem.control_points[k].position, p.sigma_m, 0});
  }
  const std::string dir = options.output_dir;
  io::WriteMeasurements(dir + "/measurements.csv", rows, /*with_motion=*/true);
  io::WriteControlPoints(dir + "/control_points.csv", points);

  YAML::Node extra;
  extra["scenario"] = scenario.name;
  extra["scenario_file"] = options.scenario_path;
  extra["seed"] = seed;
  extra["sightings"] = rows.size();
  for (const auto& r : solve_routes) extra["solve_routes"].push_back(r);
  for (const auto& r : validate_routes) extra["validate_routes"].push_back(r);
  extra["dropped_by_gimbal_limits"] = flight.dropped_by_gimbal_limits;
  extra["outliers"]["fraction"] = io::FormatDouble(scenario.outliers.fraction);
  extra["outliers"]["lines"] = YAML::Node(YAML::NodeType::Sequence);
  for (const std::size_t i : noisy.outliers) {
    extra["outliers"]["lines"].push_back(noisy.problem.observations[i].line);
  }
  // Where the control points are, and what their surveys (the file) got wrong.
  // and where the tie targets are.
  extra["control_points"] = YAML::Node(YAML::NodeType::Sequence);
  if (ties > 0) extra["tie_targets"] = YAML::Node(YAML::NodeType::Sequence);
  for (std::size_t k = 0; k < scenario.control_points.size(); ++k) {
    const geo::ScenarioPoint& p = scenario.control_points[k];
    const Eigen::Vector3d& e = noisy.survey_errors_enu_m[k];
    YAML::Node node;
    node["id"] = p.id;
    node["lat_deg"] = io::FormatDouble(p.position.lat_rad * geo::kDegPerRad);
    node["lon_deg"] = io::FormatDouble(p.position.lon_rad * geo::kDegPerRad);
    node["height_m"] = io::FormatDouble(p.position.height_m);
    if (p.tie) {
      extra["tie_targets"].push_back(node);
      continue;
    }
    node["survey_error_east_m"] = io::FormatDouble(e.x());
    node["survey_error_north_m"] = io::FormatDouble(e.y());
    node["survey_error_up_m"] = io::FormatDouble(e.z());
    extra["control_points"].push_back(node);
  }
  extra["eocal_version"] = std::string(kVersion);
  io::WriteTruthFile(dir + "/truth.yaml", scenario.truth, scenario.noise, extra);

  std::cout << "simulated " << rows.size() << " sightings of " << points.size()
            << (points.size() == 1 ? " control point" : " control points");
  if (ties > 0) std::cout << " and " << ties << " tie targets (calibrate with --tie-targets)";
  std::cout << " (seed " << seed << ")";
  if (!validate_routes.empty()) {
    std::cout << "; validation routes:";
    for (const auto& r : validate_routes) std::cout << " " << r;
  }
  std::cout << "\n";
  if (flight.dropped_by_gimbal_limits > 0) {
    std::cout << flight.dropped_by_gimbal_limits
              << " sightings were past the gimbal limits and are not in the file\n";
  }
  if (!noisy.outliers.empty()) {
    std::cout << noisy.outliers.size() << " ranges were replaced by a nearer return (lines in truth.yaml)\n";
  }
  std::cout << "wrote " << dir << "/measurements.csv, " << dir << "/control_points.csv, " << dir
            << "/truth.yaml\n";
  return 0;
}

}  // namespace

Command AddSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Fly a scenario: write the measurements a platform with the scenario's installation\n"
      "errors would log (with noise), its control points, and the truth.");
  sub->add_option("scenario", options->scenario_path, "scenario YAML (format eocal-scenario/1)")
      ->required();
  sub->add_option("-o,--output", options->output_dir,
                  "folder for measurements.csv, control_points.csv and truth.yaml (created if "
                  "missing)")
      ->required();
  sub->add_option("--seed", options->seed,
                  "random seed (default: the scenario's); the same seed gives identical files");
  return {sub, [options] { return RunSimulate(*options); }};
}

}  // namespace eocal::apps
