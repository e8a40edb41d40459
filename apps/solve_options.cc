#include "solve_options.h"

#include <algorithm>
#include <map>
#include <thread>

#include "eocal/geo/input_error.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/prior_file.h"
#include <Eigen/Cholesky>
#include "term_list.h"

namespace eocal::apps {

void AddSolveOptions(CLI::App* sub, SolveOptions& options) {
  const std::map<std::string, calib::Method> methods = {
      {"linear", calib::Method::kLinear},
      {"nonlinear", calib::Method::kNonlinear},
      {"both", calib::Method::kBoth}};
  sub->add_option("--method", options.method,
                  "linear (the paper's), nonlinear (Ceres, exact rotations) or both; with both "
                  "the file carries the nonlinear estimate and the linear one under 'linear'")
      ->transform(CLI::CheckedTransformer(methods))
      ->default_str("both")
      ->option_text("{linear,nonlinear,both}=both");  // not CLI11's map of the enum
  const std::map<std::string, calib::Loss> losses = {
      {"none", calib::Loss::kNone}, {"huber", calib::Loss::kHuber}, {"cauchy", calib::Loss::kCauchy}};
  sub->add_option("--loss", options.loss, "robust loss of the nonlinear solve: none, huber or cauchy")
      ->transform(CLI::CheckedTransformer(losses))
      ->default_str("huber")
      ->option_text("{none,huber,cauchy}=huber");
  sub->add_option("--loss-scale", options.loss_scale,
                  "robust loss scale, on the whitened residual's norm (standard deviations)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--holdout-routes", options.holdout_routes,
                  "routes (the route column) to leave out of the solve and validate on, e.g. L4,L5")
      ->delimiter(',');
  sub->add_option("--noise", options.noise_path,
                  "noise YAML (format eocal-noise/1): the input sigmas; default the paper's Table 1");
  sub->add_option("--estimate", options.estimate,
                  "the terms to estimate, KEY,KEY,... of " + AllTermKeys() +
                      " (default: the five angles), or 'auto': start from the five angles and add "
                      "the terms the model check finds the data call for and determine")
      ->delimiter(',');
  sub->add_option("--model", options.model_path,
                  "a calibration, prior or truth file: the values every term not estimated is held at "
                  "(and where the estimated ones start); default 0");
  sub->add_option("--prior", options.prior_path,
                  "a Gaussian prior on estimated terms: an eocal-prior/1 file (a lab calibration: mean, std, "
                  "correlation) or an earlier calibration file (its estimate, std and correlation); a key not "
                  "estimated in this run is ignored with a warning");
  sub->add_option("--lever-arm-m", options.lever_arm_m,
                  "x,y,z: body-frame offset in metres from the POS reference point to the gimbal's centre "
                  "of rotation (overrides --model's; default 0,0,0): held, or where the solve starts "
                  "when lever_arm_*_m are estimated")
      ->expected(3)
      ->delimiter(',');
  sub->add_option("--threads", options.threads,
                  "threads for the passes over the sightings (default: one per core); the results "
                  "are the same, to the last bit, on any count")
      ->check(CLI::NonNegativeNumber);
  AddAcceptStatusOption(sub, options.gate);
}

bool EstimateAuto(const SolveOptions& options) {
  return options.estimate.size() == 1 && options.estimate.front() == "auto";
}

calib::CalibrateOptions CalibrateOptionsFrom(const SolveOptions& options) {
  calib::CalibrateOptions calibrate;
  calibrate.method = options.method;
  calibrate.holdout_routes = options.holdout_routes;
  calibrate.nonlinear.loss = options.loss;
  calibrate.nonlinear.loss_scale = options.loss_scale;
  calibrate.nonlinear.num_threads =
      options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (!options.noise_path.empty()) calibrate.noise = io::ReadNoiseFile(options.noise_path);
  if (!options.estimate.empty() && !EstimateAuto(options)) {
    calibrate.sensor.free = calib::ParameterLayout(ParseTermList(options.estimate, "--estimate"));
  }
  RefuseFailedCalibrationFile(options.model_path, options.gate);
  RefuseFailedCalibrationFile(options.prior_path, options.gate);
  if (!options.model_path.empty()) calibrate.sensor.values = io::ReadModelValues(options.model_path);
  if (!options.prior_path.empty()) {
    const io::PriorFile file = io::ReadPriorOrCalibration(options.prior_path);
    calib::TermPrior& prior = calibrate.sensor.prior;
    prior.source = options.prior_path;
    prior.terms = file.keys;
    const int m = static_cast<int>(file.keys.size());
    prior.mean.resize(m);
    Eigen::VectorXd std(m);
    for (int a = 0; a < m; ++a) {
      prior.mean[a] = geo::At(file.mean, file.keys[a]);
      std[a] = geo::At(file.std, file.keys[a]);
    }
    const Eigen::MatrixXd correlation = file.correlation ? *file.correlation : Eigen::MatrixXd::Identity(m, m);
    prior.covariance = std.asDiagonal() * correlation * std.asDiagonal();
    if (Eigen::LLT<Eigen::MatrixXd>(correlation).info() != Eigen::Success) {
      throw InputError(options.prior_path +
                       ": the prior's correlation is not positive definite (no Gaussian has it)");
    }
  }
  if (!options.lever_arm_m.empty()) {
    for (int k = 0; k < 3; ++k) geo::At(calibrate.sensor.values, geo::kLeverArmTerms[k]) = options.lever_arm_m[k];
  }
  return calibrate;
}

std::vector<std::string> InputPathsOf(const SolveOptions& options) {
  return {options.noise_path, options.model_path, options.prior_path};
}

}  // namespace eocal::apps
