// eocal validate --measurements M.csv --control-points G.csv --calibration C.yaml [--json stats.json]

#include <iostream>
#include <memory>
#include <string>

#include "calibration_inputs.h"
#include "command.h"
#include "eocal/calib/checks/validation.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "statistics_output.h"
#include "verdict_output.h"

namespace eocal::apps {
namespace {

struct ValidateOptions {
  std::string measurements_path;
  std::string control_points_path;
  std::string calibration_path;
  std::string json_path;  // empty: no JSON
  bool ignore_unknown_targets = false;
  StatusGate gate;
};

int RunValidate(const ValidateOptions& options) {
  if (!options.json_path.empty()) {
    io::RefuseOutputOverInput(options.json_path, {options.measurements_path,
                                                  options.control_points_path,
                                                  options.calibration_path});
  }
  const io::CalibrationFile calibration = io::ReadCalibrationFile(options.calibration_path);
  RefuseFailedCalibration(options.calibration_path, calibration, options.gate);
  const CalibrationInputs in =
      ReadCalibrationInputs(options.measurements_path, options.control_points_path,
                            {.ignore_unknown_targets = options.ignore_unknown_targets,
                             .motion_required_by = geo::WhyMotionIsNeeded({}, calibration.values),
                             .time_required_by = {}});
  std::vector<std::size_t> all(in.problem.observations.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const calib::ValidationStatistics before =
      calib::Validate(in.problem, all, geo::SensorVector::Zero());
  const calib::ValidationStatistics after =
      calib::Validate(in.problem, all, calibration.values);

  std::cout << "validation of " << options.calibration_path << " (" << calibration.method
            << ") on " << options.measurements_path << "\n"
            << StatisticsTable(before, after);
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
    const nlohmann::json json = {{"before", StatisticsJson(before)}, {"after", StatisticsJson(after)}};
    io::WriteFileAtomically(options.json_path, json.dump(2) + "\n");
  }
  return 0;
}

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate",
      "Geo-location error against the control points before and after a calibration:\n"
      "sigma and mean of the longitude, latitude (degrees) and altitude (metres) errors,\n"
      "RMS and mean of the 3-D error (metres, the control point's east-north-up frame).");
  sub->add_option("--measurements", options->measurements_path, "measurements CSV (with target_id)")
      ->required();
  sub->add_option("--control-points", options->control_points_path, "control-points CSV")
      ->required();
  sub->add_option("--calibration", options->calibration_path, "calibration YAML")->required();
  sub->add_flag("--ignore-unknown-targets", options->ignore_unknown_targets,
                "skip sightings whose target_id names no control point (counted in a note) instead of "
                "refusing the file");
  sub->add_option("--json", options->json_path,
                  "also write the figures as JSON: before and after, each with rms_m, mean_m, "
                  "sigma and mean {lon_deg, lat_deg, alt_m} and n");
  AddAcceptStatusOption(sub, options->gate);
  return {sub, [options] { return RunValidate(*options); }};
}

}  // namespace eocal::apps
