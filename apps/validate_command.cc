// eocal validate --measurements M.csv --control-points G.csv --calibration C.yaml
//                [--routes V1,V2] [--noise N.yaml] [--json stats.json]

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "calibration_inputs.h"
#include "command.h"
#include "eocal/calib/checks/calibration_fit.h"
#include "eocal/calib/checks/validation.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/file_digest.h"
#include "noise_source.h"
#include "statistics_output.h"
#include "verdict_output.h"

namespace eocal::apps {
namespace {

struct ValidateOptions {
  std::string measurements_path;
  std::string control_points_path;
  std::string calibration_path;
  std::string json_path;  // empty: no JSON
  std::string noise_path;  // empty: the calibration's
  std::vector<std::string> routes;  // empty: every sighting
  bool ignore_unknown_targets = false;
  StatusGate gate;
};

// What the calibration file says of its own solve: the measurements'
// digest, the routes held out, the variance factor (eocal's keys beside the
// contract's; absent in other writers' files).
struct SolveRecord {
  std::string measurements_sha256;
  std::set<std::string> holdout_routes;
  double variance_factor = 1;
};

SolveRecord SolveRecordOf(const std::string& path) {
  SolveRecord record;
  const YAML::Node root = YAML::LoadFile(path);
  // Each level checked before the next: yaml-cpp throws on a key of a
  // missing node, and a format 1 file, or another writer's, has none of these.
  auto at = [&root](std::initializer_list<const char*> keys) {
    YAML::Node node;
    node.reset(root);  // reset, not =: a yaml-cpp assignment writes into the node it refers to
    for (const char* key : keys) {
      if (!node || !node.IsMap()) return YAML::Node();
      const YAML::Node child = static_cast<const YAML::Node&>(node)[key];
      if (!child) return YAML::Node();  // absent: an invalid node, which reset would throw on
      node.reset(child);
    }
    return node;
  };
  if (const YAML::Node sha = at({"inputs", "measurements", "sha256"}); sha && sha.IsScalar()) {
    record.measurements_sha256 = sha.Scalar();
  }
  if (const YAML::Node routes = at({"options", "holdout_routes"}); routes && routes.IsSequence()) {
    for (const YAML::Node& r : routes) {
      if (r.IsScalar()) record.holdout_routes.insert(r.Scalar());
    }
  }
  if (const YAML::Node f = at({"variance_factor"}); f && f.IsScalar()) {
    try {
      record.variance_factor = std::stod(f.Scalar());
    } catch (const std::exception&) {
      record.variance_factor = 1;
    }
  }
  return record;
}

// The sightings of `routes` (every one when empty); a route with none is
// bad input, naming the routes there are.
std::vector<std::size_t> SightingsOfRoutes(const calib::CalibrationProblem& problem,
                                           const std::vector<std::string>& routes, const std::string& path) {
  std::vector<std::size_t> set;
  std::set<std::string> present;
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const std::string& route = problem.observations[i].route;
    present.insert(route);
    if (routes.empty() || std::find(routes.begin(), routes.end(), route) != routes.end()) set.push_back(i);
  }
  for (const std::string& r : routes) {
    if (present.count(r)) continue;
    std::string names;
    for (const std::string& p : present) names += (names.empty() ? "" : ", ") + (p.empty() ? "(none)" : p);
    throw InputError("--routes " + r + ": no sighting of " + path + " is on that route (its routes: " + names + ")");
  }
  return set;
}

// The routes among `set` the calibration was solved from, when `set` is of
// the very file it was solved from (the same bytes): a fit, not a test.
std::string SolveRoutesAmong(const calib::CalibrationProblem& problem, const std::vector<std::size_t>& set,
                             const SolveRecord& record, const std::string& measurements_path) {
  if (record.measurements_sha256.empty() || record.measurements_sha256 != io::Sha256OfFile(measurements_path)) {
    return "";
  }
  std::set<std::string> solved;
  for (const std::size_t i : set) {
    const std::string& route = problem.observations[i].route;
    if (!record.holdout_routes.count(route)) solved.insert(route.empty() ? "(no route)" : route);
  }
  std::string names;
  for (const std::string& r : solved) names += (names.empty() ? "" : ",") + r;
  return names;
}

std::string Ratio(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", x);
  return text;
}

std::string FitVerdict(const calib::CalibrationFit& fit) {
  if (fit.n == 0) return "verdict: nothing to test (no ranged sighting of a control point)\n";
  if (fit.fits) {
    return "verdict: the calibration fits this flight (the errors after correction are " +
           Ratio(std::sqrt(fit.ratio)) + "x what it predicts for them)\n";
  }
  char rms[96];
  std::snprintf(rms, sizeof rms, "RMS %.2f m before, %.2f m after", fit.rms_before_m, fit.rms_after_m);
  return "verdict: this calibration does not fit this flight: " +
         (fit.worse_than_none ? "it makes the errors larger than no correction (" + std::string(rms) + ")"
                              : "the errors after correction are " + Ratio(std::sqrt(fit.ratio)) +
                                    "x what it predicts for them (" + rms + ")") +
         ". Another aircraft's calibration, the sensor remounted since, or the wrong flight: calibrate this "
         "flight, or use the calibration made for it\n";
}

int RunValidate(const ValidateOptions& options) {
  if (!options.json_path.empty()) {
    io::RefuseOutputOverInput(options.json_path, {options.measurements_path,
                                                  options.control_points_path,
                                                  options.calibration_path, options.noise_path});
  }
  const io::CalibrationFile calibration = io::ReadCalibrationFile(options.calibration_path);
  RefuseFailedCalibration(options.calibration_path, calibration, options.gate);
  const NoiseSource noise = ChooseNoise(options.noise_path, options.calibration_path);
  const CalibrationInputs in =
      ReadCalibrationInputs(options.measurements_path, options.control_points_path,
                            {.ignore_unknown_targets = options.ignore_unknown_targets,
                             .motion_required_by = geo::WhyMotionIsNeeded({}, calibration.values),
                             .time_required_by = {}});
  const std::vector<std::size_t> set = SightingsOfRoutes(in.problem, options.routes, options.measurements_path);
  const calib::ValidationStatistics before = calib::Validate(in.problem, set, geo::SensorVector::Zero());
  const calib::ValidationStatistics after = calib::Validate(in.problem, set, calibration.values);
  const SolveRecord record = SolveRecordOf(options.calibration_path);
  const calib::TermCovariance covariance =
      calib::InLayoutOrder(calibration.estimated, calibration.Covariance().value_or(Eigen::MatrixXd()));
  const calib::TargetUncertainty uncertainty(calibration.values, noise.noise, covariance.layout, covariance.covariance);
  const calib::CalibrationFit fit = calib::TestCalibrationFit(
      in.problem, set, uncertainty, geo::Geolocator(calibration.values), record.variance_factor);

  std::cout << FitVerdict(fit) << "\nvalidation of " << options.calibration_path << " (" << calibration.method
            << ") on " << options.measurements_path;
  if (!options.routes.empty()) {
    std::cout << ", routes";
    for (const std::string& r : options.routes) std::cout << " " << r;
  }
  std::cout << "\n" << StatisticsTable(before, after);
  std::cout << "against the calibration's prediction (" << noise.description
            << " and its covariance): mean chi-square per axis " << Ratio(fit.mean_chi_square)
            << ", its own variance factor " << Ratio(fit.variance_factor) << "\n";
  if (const std::string solved = SolveRoutesAmong(in.problem, set, record, options.measurements_path);
      !solved.empty()) {
    std::string held;
    for (const std::string& r : record.holdout_routes) held += (held.empty() ? "" : ",") + r;
    std::cout << "warning: these sightings include the routes the calibration was solved from (" << solved
              << "): their errors are its fit, not a validation; "
              << (held.empty() ? std::string("it held no route out (calibrate --holdout-routes does)")
                               : "validate on the routes it held out: --routes " + held)
              << "\n";
  }
  if (in.angle_only > 0) {
    std::cout << "note: " << in.angle_only
              << " sightings have no range (angle-only): they place no target by themselves and are not validated\n";
  }
  if (in.rows_without_target > 0) {
    std::cout << "note: " << in.rows_without_target
              << " sightings have no target_id and are not used\n";
  }
  if (in.rows_with_unknown_target > 0) {
    std::cout << "note: " << in.rows_with_unknown_target << " sightings name a target with no control point in "
              << options.control_points_path << " and are not used (--ignore-unknown-targets): "
              << in.unknown_targets << "\n";
  }
  if (!options.json_path.empty()) {
    const nlohmann::json json = {{"before", StatisticsJson(before)},
                                 {"after", StatisticsJson(after)},
                                 {"fit",
                                  {{"n", fit.n},
                                   {"mean_chi_square", fit.mean_chi_square},
                                   {"variance_factor", fit.variance_factor},
                                   {"ratio", fit.ratio},
                                   {"fits", fit.fits},
                                   {"worse_than_none", fit.worse_than_none}}}};
    io::WriteFileAtomically(options.json_path, json.dump(2) + "\n");
  }
  if (!fit.fits && fit.n > 0) {
    std::cout.flush();
    std::cerr << "eocal: " << options.calibration_path << " does not fit " << options.measurements_path
              << " (see the verdict)\n";
    return 1;
  }
  return 0;
}

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate",
      "Geo-location error against the control points before and after a calibration (metres\n"
      "east, north, up at each point; 3-D RMS), and whether the calibration fits this flight:\n"
      "the errors after correction against what it predicts for them (exit 1 when they are\n"
      "more than twice that, or larger than with no correction).");
  sub->add_option("--measurements", options->measurements_path, "measurements CSV (with target_id)")
      ->required();
  sub->add_option("--control-points", options->control_points_path, "control-points CSV")
      ->required();
  sub->add_option("--calibration", options->calibration_path, "calibration YAML")->required();
  sub->add_option("--routes", options->routes,
                  "validate only the sightings of these routes (the route column), e.g. V1,V2; a route with no "
                  "sighting is bad input")
      ->delimiter(',');
  sub->add_option("--noise", options->noise_path,
                  "noise YAML for the calibration's prediction (default: the noise it was solved with, which "
                  "its file records; without one, the paper's Table 1)");
  sub->add_flag("--ignore-unknown-targets", options->ignore_unknown_targets,
                "skip sightings whose target_id names no control point (counted in a note) instead of "
                "refusing the file");
  sub->add_option("--json", options->json_path,
                  "also write the figures as JSON: before, after (rms_m, mean_m, sigma and mean {lon_deg, "
                  "lat_deg, alt_m}, sigma_enu_m and mean_enu_m {east, north, up}, horizontal_rms_m, n) and fit");
  AddAcceptStatusOption(sub, options->gate);
  return {sub, [options] { return RunValidate(*options); }};
}

}  // namespace eocal::apps
