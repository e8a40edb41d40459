// eocal report --measurements M.csv --control-points G.csv
//              [--calibration C.yaml | the calibrate options] [--holdout-routes L4,L5] -o report.html

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibration_inputs.h"
#include "command.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/pipeline/term_selection.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/noise_file.h"
#include "report/calibration_report.h"
#include "solve_options.h"
#include "eocal/calib/pipeline/verdict.h"
#include "verdict_output.h"

namespace eocal::apps {
namespace {

struct ReportOptions : SolveOptions {
  std::string measurements_path, control_points_path, calibration_path, output_path;
  bool tie_targets = false;
  bool ignore_unknown_targets = false;
};

int RunReport(const ReportOptions& options) {
  if (options.control_points_path.empty() && !options.tie_targets) {
    throw InputError("--control-points is required (or --tie-targets, for a flight of tie targets alone)");
  }
  std::vector<std::string> input_paths = {options.measurements_path, options.calibration_path};
  if (!options.control_points_path.empty()) input_paths.push_back(options.control_points_path);
  for (const std::string& path : InputPathsOf(options)) input_paths.push_back(path);
  io::RefuseOutputOverInput(options.output_path, input_paths);
  io::CalibrationFile file;
  if (!options.calibration_path.empty()) {
    file = io::ReadCalibrationFile(options.calibration_path);
    RefuseFailedCalibration(options.calibration_path, file, options.gate);
  }
  const calib::CalibrateOptions calibrate = CalibrateOptionsFrom(options);
  std::string motion = geo::WhyMotionIsNeeded(geo::TermSetOf(calibrate.sensor.free.terms()), calibrate.sensor.values);
  if (motion.empty()) motion = geo::WhyMotionIsNeeded({}, file.values);
  const CalibrationInputs inputs = ReadCalibrationInputs(options.measurements_path, options.control_points_path,
                                                         {.ignore_unknown_targets = options.ignore_unknown_targets,
                                                          .tie_targets = options.tie_targets,
                                                          .motion_required_by = motion,
                                                          .time_required_by = calibrate.noise.IsCorrelated()
                                                                                  ? options.noise_path +
                                                                                        " gives errors a correlation "
                                                                                        "time (correlation_time_s)"
                                                                                  : std::string()});
  std::optional<calib::AutoEstimate> automatic;
  if (EstimateAuto(options)) automatic = calib::EstimateAutomatically(inputs.problem, calibrate);
  const calib::CalibrationResult result = automatic ? automatic->result : calib::Calibrate(inputs.problem, calibrate);

  CalibrationReportInput report;
  // The verdict: the file's when a file is shown, else the solve's.
  if (!options.calibration_path.empty()) {
    report.status = file.status.empty() ? "not recorded (a file from before verdicts)" : file.status;
    report.cause = file.status_cause;
  } else {
    const calib::Verdict verdict = calib::JudgeCalibration(inputs.problem, result, automatic ? automatic->options : calibrate,
                                                           automatic.has_value(),
                                                           {.num_threads = calibrate.nonlinear.num_threads});
    report.status = calib::StatusName(verdict.status);
    report.cause = verdict.cause();
    report.next = verdict.advice().action;
    // A rerun of this report with the options changed: report takes every
    // option calibrate's advice changes.
    const calib::Advice& next = verdict.advice();
    const bool calibrate_only = std::any_of(next.options.begin(), next.options.end(),
                                            [](const auto& o) { return o.first == "--estimate-noise"; });
    if (!calibrate_only) {
      report.command = AdviceCommand(next, {options.measurements_path, options.control_points_path, CommandLine()});
    }
  }
  report.inputs = &inputs;
  report.result = &result;
  report.calibration = options.calibration_path.empty() ? nullptr : &file;
  report.calibration_path = options.calibration_path;
  report.calibrate_options = automatic ? automatic->options : calibrate;
  report.automatic = automatic ? &*automatic : nullptr;
  std::string routes;
  for (const std::string& r : options.holdout_routes) routes += (routes.empty() ? "" : ",") + r;
  report.options = {{"method", calib::MethodName(options.method)},
                    {"loss", calib::LossName(options.loss)},
                    {"loss scale (whitened norm)", std::to_string(options.loss_scale)},
                    {"held-out routes", routes.empty() ? "none" : routes},
                    {"estimate", EstimateAuto(options) ? "auto: " + report.calibrate_options.sensor.free.Keys()
                                                       : report.calibrate_options.sensor.free.Keys()},
                    {"noise", options.noise_path.empty() ? "the paper's Table 1 (default)" : options.noise_path}};
  io::WriteFileAtomically(options.output_path, CalibrationReportHtml(report));
  std::cout << "report written to " << options.output_path << " (one HTML file; opens offline)\n";
  if (inputs.rows_with_unknown_target > 0) {
    std::cout << "note: " << inputs.rows_with_unknown_target << " sightings name a target with no control point in "
              << options.control_points_path << " and are not used (--ignore-unknown-targets): "
              << inputs.unknown_targets << "\n";
  }
  return 0;
}

}  // namespace

Command AddReportCommand(CLI::App& app) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Write one self-contained HTML page of a calibration: estimates, correlations, warnings,\n"
      "convergence, error box plots and scatter before/after, residuals, statistics, inputs.");
  sub->add_option("--measurements", options->measurements_path, "measurements CSV (with target_id)")->required();
  sub->add_option("--control-points", options->control_points_path,
                  "control-points CSV (required unless --tie-targets)");
  CLI::Option* ties = sub->add_flag("--tie-targets", options->tie_targets,
                "a target_id that names no control point is a tie target, solved for (as calibrate --tie-targets)");
  sub->add_flag("--ignore-unknown-targets", options->ignore_unknown_targets,
                "skip sightings whose target_id names no control point (counted in a note) instead of refusing "
                "the file")
      ->excludes(ties);
  sub->add_option("--calibration", options->calibration_path,
                  "show this calibration file's estimate (else the one solved from the data)");
  sub->add_option("-o,--output", options->output_path, "the HTML page to write")->required();
  AddSolveOptions(sub, *options);
  return {sub, [options] { return RunReport(*options); }};
}

}  // namespace eocal::apps
