// eocal locate --measurements M.csv [--calibration C.yaml] -o targets.csv
//              [--noise noise.yaml] [--control-points G.csv] [--geojson map.geojson]
//
// Stationary targets (docs/command_line.md): one row per target_id, its
// position from all its sightings with the calibration held, its
// uncertainty (the sightings' noise averaged, the calibration's added once)
// and whether its sightings agree with one point.

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "command.h"
#include "eocal/calib/targets/locate.h"
#include "eocal/calib/checks/model_check.h"
#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/geo/input_error.h"
#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/control_points.h"
#include "eocal/io/geojson_writer.h"
#include "eocal/io/located_targets_file.h"
#include "eocal/io/measurements.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"
#include "noise_source.h"
#include "terrain_options.h"
#include "verdict_output.h"

namespace eocal::apps {
namespace {

struct LocateOptions {
  std::string measurements_path, calibration_path, output_path, noise_path, control_points_path, geojson_path;
  int threads = 0;
  TerrainOptions terrain;
  StatusGate gate;
};

// A target whose sightings disagree with one point at this p is named.
constexpr double kInconsistentP = 0.001;
// The control points' mean chi-square per axis beyond which the calibration
// does not fit the flight: errors twice their predicted size (as validate's
// CalibrationFitOptions::max_ratio).
constexpr double kMisfitRatio = 4;

int RunLocate(const LocateOptions& options) {
  std::vector<std::string> inputs = {options.measurements_path};
  for (const std::string& p : {options.calibration_path, options.noise_path, options.control_points_path}) {
    if (!p.empty()) inputs.push_back(p);
  }
  for (const std::string& output : {options.output_path, options.geojson_path}) {
    if (!output.empty()) io::RefuseOutputOverInput(output, inputs);
  }
  io::CalibrationFile calibration;  // all zero: before correction
  if (!options.calibration_path.empty()) {
    calibration = io::ReadCalibrationFile(options.calibration_path);
    RefuseFailedCalibration(options.calibration_path, calibration, options.gate);
  }
  const NoiseSource source = ChooseNoise(options.noise_path, options.calibration_path);
  const geo::SightingNoise& noise = source.noise;
  std::unordered_map<std::string, geo::EnuFrame> control_frames;
  if (!options.control_points_path.empty()) {
    for (const io::ControlPoint& p : io::ReadControlPoints(options.control_points_path)) {
      control_frames.emplace(p.id, geo::EnuFrame(p.position));
    }
  }

  // A terrain places the sightings without a range (terrain_uncertainty.h).
  const std::unique_ptr<geo::Terrain> terrain = OpenTerrain(options.terrain);
  const std::unique_ptr<geo::TerrainReader> terrain_reader = terrain ? terrain->NewReader() : nullptr;
  const calib::TermCovariance file_covariance = calib::InLayoutOrder(calibration.estimated, calibration.Covariance().value_or(Eigen::MatrixXd()));
  const calib::TargetUncertainty uncertainty(calibration.values, noise, file_covariance.layout,
                                             file_covariance.covariance);
  const geo::Geolocator geolocator(calibration.values);
  std::vector<std::optional<calib::TerrainSighting>> placed;
  std::size_t without_crossing = 0, first_line_without_crossing = 0;

  // Every sighting with a target_id, grouped by it in order of first sight.
  io::MeasurementReader reader(options.measurements_path,
                               {.require_target_id = true, .allow_angle_only = terrain != nullptr});
  const bool has_row_sigma = reader.has_row_sigma();
  if (const std::string why = geo::WhyMotionIsNeeded({}, calibration.values, "the calibration's"); !why.empty()) {
    io::RequireMotionColumns(reader, why);
  }
  std::vector<geo::Sighting> sightings;
  std::vector<int> target_of;
  // What the sightings share beyond the noise file's sigmas: each
  // column's correlation time (with every row's time) and the rows' own sigmas.
  calib::SightingCorrelation correlation;
  correlation.correlation_time_s = noise.correlation_time_s;
  std::vector<std::string> ids;
  std::unordered_map<std::string, int> index_of;
  std::size_t without_id = 0;
  io::Measurement m;
  while (reader.Next(m)) {
    if (m.target_id.empty()) {
      ++without_id;
      continue;
    }
    std::optional<calib::TerrainSighting> on_terrain;
    if (!m.ranged) {
      on_terrain = calib::PlaceOnTerrain(uncertainty, m.sighting, geolocator, *terrain, *terrain_reader);
      if (!on_terrain) {
        if (without_crossing++ == 0) first_line_without_crossing = m.line;
        continue;
      }
      m.sighting = on_terrain->at_crossing;
    }
    const auto [it, inserted] = index_of.emplace(m.target_id, static_cast<int>(ids.size()));
    if (inserted) ids.push_back(m.target_id);
    if (noise.IsCorrelated() && !m.time_s) {
      throw InputError(options.measurements_path + ":" + std::to_string(m.line) + ": " + source.path +
                       " gives errors a correlation time (correlation_time_s), which needs each sighting's time, "
                       "but this row has no time_s" +
                       (reader.has_time() ? "" : " (the file has no time_s column)"));
    }
    sightings.push_back(m.sighting);
    placed.push_back(on_terrain);
    target_of.push_back(it->second);
    if (noise.IsCorrelated()) correlation.time_s.push_back(*m.time_s);
    if (has_row_sigma) correlation.row_sigma.push_back(m.row_sigma);
  }
  reader.CheckAnglesLookLikeDegrees();
  if (ids.empty()) throw InputError(options.measurements_path + ": no sighting has a target_id: nothing to locate");

  const bool any_placed = std::any_of(placed.begin(), placed.end(), [](const auto& p) { return p.has_value(); });
  const int threads = options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::vector<calib::LocatedTarget> located = calib::LocateTargets(
      sightings, target_of, static_cast<int>(ids.size()), geolocator, uncertainty, threads, correlation,
      any_placed ? placed : std::vector<std::optional<calib::TerrainSighting>>{});

  const bool with_errors = !control_frames.empty();
  std::vector<io::LocatedTargetRow> rows(ids.size());
  std::optional<io::GeoJsonWriter> map;
  if (!options.geojson_path.empty()) map.emplace(options.geojson_path);
  std::vector<std::string> inconsistent;
  std::size_t with_control_point = 0, calibration_bound = 0, tested = 0;
  double control_chi_square = 0;  // of the control points' located errors, against their covariance
  for (std::size_t t = 0; t < ids.size(); ++t) {
    const calib::LocatedTarget& target = located[t];
    const calib::TargetErrorFigures f = calib::ErrorFiguresOf(target.covariance());
    io::LocatedTargetRow& row = rows[t];
    row = {ids[t], target.position, f.sigma_enu_m, f.ce90_m, f.le90_m, target.sightings, std::nullopt,
           target.chi2, static_cast<std::size_t>(target.dof), target.p_value,
           target.covariance().trace() > 0 ? target.calibration_covariance.trace() / target.covariance().trace() : 0.0};
    calibration_bound += row.calibration_share > 0.5;
    if (const auto frame = control_frames.find(ids[t]); with_errors && frame != control_frames.end()) {
      row.error_enu_m = frame->second.EnuFromEcef(geo::EcefFromGeodetic(target.position));
      ++with_control_point;
      const Eigen::LDLT<Eigen::Matrix3d> c(target.covariance());
      if (c.info() == Eigen::Success && c.vectorD().minCoeff() > 0) {
        control_chi_square += row.error_enu_m->dot(c.solve(*row.error_enu_m));
      }
    }
    tested += target.dof > 0;
    if (target.dof > 0 && target.p_value < kInconsistentP) {
      inconsistent.push_back(ids[t] + " (" + std::to_string(target.sightings) + " sightings, chi-square " +
                             io::FormatDouble(std::round(target.chi2 * 10) / 10) + " for " + std::to_string(target.dof) +
                             " dof, " + calib::DescribeP(target.p_value) + ")");
    }
    if (map) {
      nlohmann::json properties = {{"target_id", ids[t]}, {"ce90_m", f.ce90_m}, {"le90_m", f.le90_m},
                                   {"sightings", target.sightings}, {"p_value", target.p_value}};
      if (row.error_enu_m) properties["error_m"] = row.error_enu_m->norm();
      map->AddPoint(target.position, properties);
    }
  }
  io::WriteLocatedTargets(options.output_path, rows, with_errors);
  if (map) map->Commit();

  std::cout << "located " << ids.size() << " targets from " << sightings.size() << " sightings"
            << (options.calibration_path.empty() ? std::string(" before correction (no calibration)")
                                                 : " with the calibration " + options.calibration_path)
            << " -> " << options.output_path << "\n";
  if (without_id > 0) std::cout << without_id << " sightings have no target_id and were not used\n";
  if (terrain) {
    const std::size_t on = static_cast<std::size_t>(std::count_if(placed.begin(), placed.end(), [](const auto& p) { return p.has_value(); }));
    std::cout << on << " sightings without a range placed where their line of sight meets "
              << TerrainDescription(options.terrain)
              << " (each target's uncertainty counts the terrain's height error once: its sightings meet it at one "
                 "point)\n";
    if (without_crossing > 0) {
      std::cout << "warning: " << without_crossing
                << " sightings without a range meet no terrain and were not used (first: line "
                << first_line_without_crossing << ")\n";
    }
  }
  if (file_covariance.layout.size() > 0) {
    std::cout << "each target's uncertainty is its sightings' noise, averaged over them, plus the calibration's ("
              << file_covariance.layout.Keys()
              << "), common to all its sightings: more sightings do not reduce that part; it is more than half of "
                 "the variance for "
              << calibration_bound << " of " << ids.size() << " targets (calibration_share)\n";
  } else {
    std::cout << "the calibration has no covariance: each target's uncertainty is its sightings' noise alone\n";
  }
  std::cout << "the sightings' noise: " << source.description << "\n";
  if (with_errors) std::cout << with_control_point << " targets name a control point (error columns)\n";
  if (noise.IsCorrelated()) {
    std::cout << "the errors " << source.path
              << " correlates in time are not averaged down as independent ones: each target's position and std "
                 "are the generalised least-squares ones over its sightings in time\n";
  }
  if (has_row_sigma) std::cout << "each row's own sigma columns (sigma_*) replace the noise file's for that row\n";
  // The calibration against this flight, before any target is blamed: the
  // control points located beyond what their covariance allows, or most
  // targets' sightings disagreeing (what another aircraft's calibration, or
  // a remounted sensor, does to every target at once).
  const double control_ratio = with_control_point > 0 ? control_chi_square / (3.0 * with_control_point) : 0;
  const bool misfit_at_points = with_control_point > 0 && control_ratio > kMisfitRatio;
  const bool misfit_by_targets = tested >= 2 && 2 * inconsistent.size() > tested;
  if (misfit_at_points || misfit_by_targets) {
    std::cout << "warning: this calibration does not fit this flight: "
              << (misfit_at_points ? "the control points are located " + io::FormatDouble(std::round(std::sqrt(control_ratio) * 10) / 10) +
                                         "x farther from their survey than their uncertainty allows (" +
                                         std::to_string(with_control_point) + " points)"
                                   : std::to_string(inconsistent.size()) + " of " + std::to_string(tested) +
                                         " targets' sightings disagree with one point")
              << " (another aircraft's calibration, the sensor remounted since, or the wrong flight); "
              << (options.control_points_path.empty()
                      ? std::string("check it against control points with eocal validate")
                      : "see: " + ShellCommand({"validate", "--measurements", options.measurements_path,
                                                "--control-points", options.control_points_path, "--calibration",
                                                options.calibration_path}))
              << "\n";
  }
  for (std::size_t k = 0; k < inconsistent.size() && k < 20; ++k) {
    std::cout << "warning: target " << inconsistent[k]
              << ": its sightings do not agree with one point (a moving target, or one id given to two features?)\n";
  }
  if (inconsistent.size() > 20) {
    std::cout << "warning: " << inconsistent.size() - 20 << " more targets fail the consistency test (p_value < 0.001 "
              << "in the file)\n";
  }
  if (map) std::cout << "map of the located targets written to " << options.geojson_path << " (GeoJSON)\n";
  if (misfit_at_points) {
    std::cout.flush();
    std::cerr << "eocal: " << options.calibration_path << " does not fit " << options.measurements_path
              << ": the control points are located beyond their uncertainty (the file is written, with their errors)\n";
    return 1;
  }
  return 0;
}

}  // namespace

Command AddLocateCommand(CLI::App& app) {
  auto options = std::make_shared<LocateOptions>();
  CLI::App* sub = app.add_subcommand(
      "locate",
      "Locate stationary targets: one row per target_id, its position by weighted least squares from all its\n"
      "sightings with the calibration held, its 1-sigma, CE90 and LE90 (the sightings' noise averaged plus the\n"
      "calibration's covariance, which does not shrink with more sightings), and a chi-square of whether its\n"
      "sightings agree with one point.");
  sub->add_option("--measurements", options->measurements_path, "measurements CSV with target_id")->required();
  sub->add_option("--calibration", options->calibration_path,
                  "calibration YAML (every term applied; its std and correlation give the calibration's share)");
  sub->add_option("-o,--output", options->output_path, "targets CSV to write (atomically)")->required();
  sub->add_option("--noise", options->noise_path,
                  "noise YAML (default: the noise the calibration was solved with, which its file records; "
                  "without one, the paper's Table 1)");
  sub->add_option("--control-points", options->control_points_path,
                  "control-points CSV: error_east_m, error_north_m, error_up_m for the ids that name one");
  sub->add_option("--geojson", options->geojson_path, "also write the located targets as GeoJSON, with ce90_m");
  sub->add_option("--threads", options->threads, "threads (default: one per core); the file is the same on any");
  AddTerrainOptions(sub, options->terrain);
  AddAcceptStatusOption(sub, options->gate);
  return {sub, [options] { return RunLocate(*options); }};
}

}  // namespace eocal::apps
