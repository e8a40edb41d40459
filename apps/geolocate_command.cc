// eocal geolocate --measurements M.csv [--calibration C.yaml] -o targets.csv

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "progress_line.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/calib/targets/terrain_uncertainty.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/control_points.h"
#include "eocal/io/geolocate_file.h"
#include "eocal/io/noise_file.h"
#include "noise_source.h"
#include "terrain_options.h"
#include "verdict_output.h"

namespace eocal::apps {
namespace {

struct GeolocateOptions {
  std::string measurements_path;
  std::string calibration_path;     // empty: before correction
  std::string control_points_path;  // empty: no error columns
  std::string output_path;
  std::string geojson_path;  // empty: no map export
  std::vector<double> lever_arm_m;  // empty: the calibration's, else zero
  bool uncertainty = false;         // append sigma_*_m, ce90_m, le90_m
  std::string noise_path;           // empty: the paper's Table 1
  TerrainOptions terrain;
  StatusGate gate;
};

int RunGeolocate(const GeolocateOptions& options) {
  io::CalibrationFile calibration;  // all zero: before correction
  if (!options.calibration_path.empty()) {
    calibration = io::ReadCalibrationFile(options.calibration_path);
    RefuseFailedCalibration(options.calibration_path, calibration, options.gate);
  }
  if (!options.lever_arm_m.empty()) {
    for (int k = 0; k < 3; ++k) geo::At(calibration.values, geo::kLeverArmTerms[k]) = options.lever_arm_m[k];
  }
  std::vector<io::ControlPoint> control_points;
  if (!options.control_points_path.empty()) {
    io::RefuseOutputOverInput(options.output_path, {options.control_points_path});
    if (!options.geojson_path.empty()) {
      io::RefuseOutputOverInput(options.geojson_path, {options.control_points_path});
    }
    control_points = io::ReadControlPoints(options.control_points_path);
  }
  if (!options.noise_path.empty() && !options.uncertainty) {
    throw InputError("--noise is the input noise of --uncertainty: it needs --uncertainty");
  }
  const geo::Geolocator geolocator(calibration.values);
  // The calibration's covariance from its std and correlation (a format 1
  // file without std has none: the noise alone).
  const calib::TermCovariance file_covariance = calib::InLayoutOrder(calibration.estimated, calibration.Covariance().value_or(Eigen::MatrixXd()));
  const calib::ParameterLayout& estimated = file_covariance.layout;
  const Eigen::MatrixXd& covariance = file_covariance.covariance;
  std::optional<calib::TargetUncertainty> target_uncertainty;
  io::RowUncertainty uncertainty;
  const NoiseSource noise = options.uncertainty ? ChooseNoise(options.noise_path, options.calibration_path)
                                                : NoiseSource{};
  if (options.uncertainty) {
    target_uncertainty.emplace(calibration.values, noise.noise, estimated, covariance);
    uncertainty = [&](const geo::Sighting& s, const geo::NoiseVector& row_sigma) {
      const calib::TargetUncertainty::Located located =
          target_uncertainty->LocateWithUncertainty(s, geolocator, row_sigma);
      const calib::TargetErrorFigures f = calib::ErrorFiguresOf(located.covariance.total());
      return io::LocatedWithUncertainty{
          located.target_in_ecef_m, located.target,
          {f.sigma_enu_m.x(), f.sigma_enu_m.y(), f.sigma_enu_m.z(), f.ce90_m, f.le90_m}};
    };
  }
  const std::unique_ptr<geo::Terrain> terrain = OpenTerrain(options.terrain);
  io::TerrainGeolocation on_terrain;
  on_terrain.terrain = terrain.get();
  if (terrain && options.uncertainty) {
    on_terrain.uncertainty = [&](const geo::Sighting& s, const geo::NoiseVector& row_sigma,
                                 geo::TerrainReader& reader) -> std::optional<io::LocatedWithUncertainty> {
      const std::optional<calib::TargetUncertainty::Located> located =
          calib::LocateOnTerrainWithUncertainty(*target_uncertainty, s, geolocator, *terrain, reader, row_sigma);
      if (!located) return std::nullopt;
      const calib::TargetErrorFigures f = calib::ErrorFiguresOf(located->covariance.total());
      return io::LocatedWithUncertainty{
          located->target_in_ecef_m, located->target,
          {f.sigma_enu_m.x(), f.sigma_enu_m.y(), f.sigma_enu_m.z(), f.ce90_m, f.le90_m}};
    };
  }
  io::GeolocateFileSummary summary;
  {
    ProgressLine progress("geolocate " + options.measurements_path);
    summary = io::GeolocateFile(options.measurements_path, options.output_path, geolocator, control_points,
                                options.geojson_path, uncertainty, [&](std::size_t done, std::size_t total) {
                                  progress.Update(done / 1e6, total / 1e6, "MB");
                                }, on_terrain);
  }
  std::cout << "geolocated " << summary.rows << " sightings "
            << (options.calibration_path.empty()
                    ? std::string("before correction (no calibration)")
                    : "with the " + calibration.method + " calibration " + options.calibration_path)
            << " -> " << options.output_path << "\n";
  if (terrain) {
    std::cout << summary.rows_on_terrain << " sightings without a range placed where their line of sight meets "
              << TerrainDescription(options.terrain) << "\n";
    if (summary.rows_without_crossing > 0) {
      std::cout << "warning: " << summary.rows_without_crossing
                << " sightings without a range have a line of sight that meets no terrain (first: line "
                << summary.first_line_without_crossing << "); their target columns are empty\n";
    }
  }
  if (!control_points.empty()) {
    std::cout << summary.rows_with_control_point
              << " sightings have error columns (target minus control point, metres ENU)\n";
    if (summary.rows_with_unknown_target > 0) {
      std::cout << "warning: " << summary.rows_with_unknown_target
                << " sightings name a target_id not in " << options.control_points_path
                << " (first: '" << summary.first_unknown_target
                << "'); their error columns are empty\n";
    }
  }
  if (options.uncertainty && summary.has_row_sigma) {
    std::cout << "each row's own sigma columns (sigma_*) replace the noise file's in its uncertainty; the target's "
                 "1-sigma columns are target_sigma_east_m, target_sigma_north_m, target_sigma_up_m beside them\n";
  }
  if (options.uncertainty) {
    std::cout << "each target's 1-sigma east, north, up, CE90 and LE90 (m): the input noise ("
              << noise.description << ")"
              << (target_uncertainty->has_calibration_covariance()
                      ? " and the calibration's covariance (" + estimated.Keys() + ")"
                      : std::string(" alone (no calibration covariance)"))
              << "\n";
  }
  if (!options.geojson_path.empty()) {
    std::cout << "map of the targets written to " << options.geojson_path << " (GeoJSON)\n";
  }
  return 0;
}

}  // namespace

Command AddGeolocateCommand(CLI::App& app) {
  auto options = std::make_shared<GeolocateOptions>();
  CLI::App* sub = app.add_subcommand(
      "geolocate",
      "Geo-locate the target of every sighting, with or without a calibration.\n"
      "Writes every input column, in input order, then target_lat_deg, target_lon_deg,\n"
      "target_height_m (WGS-84 degrees and ellipsoidal metres); rows in input order.\n"
      "A row with an empty range_m (no laser range) needs --dem or --ground-height-m: its\n"
      "target is where its line of sight meets the terrain, empty where it meets none.");
  sub->add_option("--measurements", options->measurements_path,
                  "measurements CSV (docs/formats.md: lat_deg, lon_deg, height_m, roll_deg, "
                  "pitch_deg, yaw_deg, gimbal_azimuth_deg, gimbal_pitch_deg, range_m)")
      ->required();
  sub->add_option("--calibration", options->calibration_path,
                  "calibration YAML (format eocal-calibration/1 or /2; every term applied); without "
                  "it, targets are geo-located before correction (every term zero)");
  sub->add_option("--control-points", options->control_points_path,
                  "control-points CSV: adds error_east_m, error_north_m, error_up_m (target "
                  "minus the row's control point, metres, in its east-north-up frame)");
  sub->add_option("-o,--output", options->output_path,
                  "output CSV, written atomically; must not be the input")
      ->required();
  sub->add_option("--geojson", options->geojson_path,
                  "also write the targets as RFC 7946 GeoJSON points (row, target_id, route, "
                  "error_m when a control point is known), for QGIS");
  sub->add_option("--lever-arm-m", options->lever_arm_m,
                  "x,y,z: body-frame offset in metres from the POS reference point to the "
                  "gimbal's centre of rotation (overrides the calibration's; default 0,0,0)")
      ->expected(3)
      ->delimiter(',');
  sub->add_flag("--uncertainty", options->uncertainty,
                "append sigma_east_m, sigma_north_m, sigma_up_m, ce90_m, le90_m after the target columns: the "
                "input noise propagated through the model, plus the calibration's covariance when the file has "
                "one (CE90 exact for an elliptical error)");
  sub->add_option("--noise", options->noise_path,
                  "noise YAML (format eocal-noise/1 or 2) for --uncertainty (default: the noise the calibration was "
                  "solved with, which its file records; without one, the paper's Table 1)");
  AddTerrainOptions(sub, options->terrain);
  AddAcceptStatusOption(sub, options->gate);
  return {sub, [options] { return RunGeolocate(*options); }};
}

}  // namespace eocal::apps
