// eocal report --measurements M.csv --control-points G.csv
//              [--calibration C.yaml | the calibrate options] [--holdout-routes L4,L5] -o report.html

#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "calibration_inputs.h"
#include "command.h"
#include "eocal/calib/calibrate.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/noise_file.h"
#include "report/calibration_report.h"

namespace eocal::apps {
namespace {

struct ReportOptions {
  std::string measurements_path, control_points_path, calibration_path, noise_path, output_path;
  calib::Method method = calib::Method::kBoth;
  calib::Loss loss = calib::Loss::kHuber;
  double loss_scale = calib::NonlinearOptions().loss_scale;
  std::vector<std::string> holdout_routes;
};

int RunReport(const ReportOptions& options) {
  io::RefuseOutputOverInput(options.output_path, {options.measurements_path, options.control_points_path,
                                                  options.calibration_path, options.noise_path});
  CalibrationInputs inputs = ReadCalibrationInputs(options.measurements_path, options.control_points_path);
  io::CalibrationFile file;
  if (!options.calibration_path.empty()) {
    file = io::ReadCalibrationFile(options.calibration_path);
    inputs.problem.lever_arm_in_body_m = file.lever_arm_in_body_m;
  }
  calib::CalibrateOptions calibrate;
  calibrate.method = options.method;
  calibrate.holdout_routes = options.holdout_routes;
  calibrate.nonlinear.loss = options.loss;
  calibrate.nonlinear.loss_scale = options.loss_scale;
  if (!options.noise_path.empty()) calibrate.noise = io::ReadNoiseFile(options.noise_path);
  const calib::CalibrationResult result = calib::Calibrate(inputs.problem, calibrate);

  CalibrationReportInput report;
  report.inputs = &inputs;
  report.result = &result;
  report.calibration = options.calibration_path.empty() ? nullptr : &file;
  report.calibration_path = options.calibration_path;
  report.calibrate_options = calibrate;
  std::string routes;
  for (const std::string& r : options.holdout_routes) routes += (routes.empty() ? "" : ",") + r;
  report.options = {{"method", calib::MethodName(options.method)},
                    {"loss", calib::LossName(options.loss)},
                    {"loss scale (whitened norm)", std::to_string(options.loss_scale)},
                    {"held-out routes", routes.empty() ? "none" : routes},
                    {"noise", options.noise_path.empty() ? "the paper's Table 1 (default)" : options.noise_path}};
  io::WriteFileAtomically(options.output_path, CalibrationReportHtml(report));
  std::cout << "report written to " << options.output_path << " (one HTML file; opens offline)\n";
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
  sub->add_option("--control-points", options->control_points_path, "control-points CSV")->required();
  sub->add_option("--calibration", options->calibration_path,
                  "show this calibration file's estimate (else the one solved from the data)");
  sub->add_option("-o,--output", options->output_path, "the HTML page to write")->required();
  const std::map<std::string, calib::Method> methods = {
      {"linear", calib::Method::kLinear}, {"nonlinear", calib::Method::kNonlinear}, {"both", calib::Method::kBoth}};
  sub->add_option("--method", options->method, "as calibrate: linear, nonlinear or both")
      ->transform(CLI::CheckedTransformer(methods))
      ->default_str("both");
  const std::map<std::string, calib::Loss> losses = {
      {"none", calib::Loss::kNone}, {"huber", calib::Loss::kHuber}, {"cauchy", calib::Loss::kCauchy}};
  sub->add_option("--loss", options->loss, "as calibrate: none, huber or cauchy")
      ->transform(CLI::CheckedTransformer(losses))
      ->default_str("huber");
  sub->add_option("--loss-scale", options->loss_scale, "as calibrate")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--holdout-routes", options->holdout_routes, "routes to hold out and validate on")->delimiter(',');
  sub->add_option("--noise", options->noise_path, "noise YAML (default the paper's Table 1)");
  return {sub, [options] { return RunReport(*options); }};
}

}  // namespace eocal::apps
